"""The AIR-2 simulator node (``air2_sim``): the robot on its spherical tank in PyBullet, as a ROS node.

All topic names are relative: the launch file pushes the robot's namespace (``/air2``).

:Subscribed topics:
    ``<wheel>_wheel/command`` (std_msgs/Float64)
        wheel speed of the brushless motor, rad/s (positive rolls along the steering angle); 0 holds the
        wheel (a brake by default, ``~wheel_hold``). Clipped to the URDF's speed limit. ``<wheel>`` is
        front, rear, left or right.
    ``<wheel>_steer/command`` (std_msgs/Float64)
        steering angle of the servo, rad, within the URDF's limits (clipped, with a warning).
    Non-finite commands are ignored with a warning. A wheel whose speed command is older than
    ``~command_timeout`` is stopped and held (the controller is gone; the robot must not drive off).

:Published topics:
    ``joint_states`` (sensor_msgs/JointState) at ``~joint_state_rate``: the eight joints in the order
    front, rear, left, right steering joints then the same four wheel joints (``kinematics.JOINT_NAMES``),
    positions and velocities, as the encoders read them.
    ``imu`` (sensor_msgs/Imu, frame base_link) at ``~imu_rate``: angular velocity and linear acceleration
    (with gravity) in the body frame plus Gaussian noise of std ``~imu_gyro_noise`` / ``~imu_accel_noise``,
    orientation in the world frame (noise-free; its covariance says so).
    ``ground_truth/odom`` (nav_msgs/Odometry, frame world, child base_link) at ``~ground_truth_rate``:
    FOR EVALUATION ONLY. Pose in the world (origin at the tank's centre, z up); twist in base_link, so
    linear.x/y are the velocities in the tank's tangent plane, linear.z the normal one (about 0 while
    attached) and angular.z is theta_dot.
    ``/tf`` world -> base_link from the ground truth, when ``~publish_tf`` (robot_state_publisher adds
    the wheels from joint_states).
    ``tank_marker`` (visualization_msgs/Marker, latched): the tank, for RViz.
    ``/clock`` (rosgraph_msgs/Clock) at ``~clock_rate`` with /use_sim_time, paced by ``~real_time_factor``;
    without sim time the node runs in real time on wall time.

:ROS Parameters:
    The node's own (``NODE_PARAMS`` below) and the physical ones (``plant.PHYSICAL_PARAMS``, with their
    reasons in config/air2.yaml). The list that follows here (see ``pydoc``) is appended from those specs,
    so that it cannot drift from them: each name, its default and its meaning with the unit.
"""
import math
import threading
import time

import numpy as np

from tutorial_controller import params as P
from tutorial_controller.air2.kinematics import JOINT_NAMES, STEER_COMMAND, WHEEL_COMMAND, WHEELS
from tutorial_controller.air2.plant import (PHYSICAL_PARAMS, Air2Plant, body_twist,
                                            default_urdf_path, imu_reading)
from tutorial_controller.ros.realtime import priority_param
from tutorial_controller.sim.clock import Schedule, SimClock, to_ns
from tutorial_controller.ros.tuning import SIMULATOR_STALL_GUARD, TUNING_PARAM, Tuning, publisher
from tutorial_controller.ros.tuning.clock import take_over_clock
from tutorial_controller.ros.simulator import WallThrottle, run_simulator, stamp

GROUND_TRUTH_TOPIC = 'ground_truth/odom'
TANK_MARKER_TOPIC = 'tank_marker'

NODE_PARAMS = [
    P.Param('physics_rate', 200.0, float, P.positive, 'physics steps per simulated second'),
    P.Param('real_time_factor', 1.0, float, None,
            'simulated seconds per wall second with /use_sim_time; <= 0: as fast as possible'),
    P.Param('gui', False, bool, None, 'open the PyBullet GUI'),
    P.Param('urdf', '', str, None, 'URDF path; empty: the package\'s urdf/air2.urdf'),
    P.Param('joint_state_rate', 50.0, float, P.positive, 'encoder readings (joint_states) per simulated s'),
    P.Param('imu_rate', 100.0, float, P.positive, 'IMU readings per simulated second'),
    P.Param('imu_gyro_noise', 0.02, float, P.non_negative, 'std dev of the gyro noise, rad/s'),
    P.Param('imu_accel_noise', 0.1, float, P.non_negative, 'std dev of the accelerometer noise, m/s^2'),
    P.Param('ground_truth_rate', 50.0, float, P.positive, 'ground_truth/odom (and TF) per simulated second'),
    P.Param('clock_rate', 100.0, float, P.positive,
            '/clock messages per simulated second (sim time only); the controllers tick at 100 Hz, and each '
            '/clock goes to every node: at 200 Hz it was 80 percent of the sends'),
    P.Param('seed', 0, int, None, 'seed of the IMU noise'),
    priority_param("the simulator's"),
    TUNING_PARAM,
    P.Param('command_timeout', 1.0, float, P.non_negative,
            'a wheel speed command older than this (s of sim time) is replaced by a hold; 0: never'),
    P.Param('publish_tf', True, bool, None, 'broadcast world -> base_link from the ground truth'),
    P.Param('world_frame', 'world', str, None, 'frame of the tank (origin at its centre)'),
    P.Param('base_frame', 'base_link', str, None, 'the body frame (the URDF\'s root link)'),
    P.Param('start_time', 0.0, float, P.non_negative, 'simulated time at start, s'),
]
PARAMS = NODE_PARAMS + PHYSICAL_PARAMS

if __doc__:   # absent under python -OO
    __doc__ += ''.join('\n    ``~%s`` (default %r): %s' % (p.name, p.default, p.doc) for p in PARAMS)


def covariance(std):
    """A 3x3 diagonal covariance, row-major, as sensor_msgs/Imu wants it."""
    v = std * std
    return [v, 0.0, 0.0, 0.0, v, 0.0, 0.0, 0.0, v]


class Air2Sim(object):
    def __init__(self, cfg, use_sim_time):
        import rospy
        from geometry_msgs.msg import TransformStamped
        from nav_msgs.msg import Odometry
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import Imu, JointState
        from std_msgs.msg import Float64
        from tf2_msgs.msg import TFMessage
        from visualization_msgs.msg import Marker
        self._rospy = rospy
        self._msgs = dict(Clock=Clock, Imu=Imu, JointState=JointState, Odometry=Odometry, TFMessage=TFMessage,
                          TransformStamped=TransformStamped, Marker=Marker)
        self.cfg = cfg
        self.tuning = Tuning(cfg['transport_tuning'])
        self.use_sim_time = use_sim_time
        self.step_s = 1.0 / cfg['physics_rate']
        self.plant = Air2Plant(cfg['urdf'] or default_urdf_path(), cfg, self.step_s, gui=cfg['gui'])
        rtf = cfg['real_time_factor'] if use_sim_time else 1.0
        if not use_sim_time and cfg['real_time_factor'] != 1.0:
            rospy.logwarn('air2_sim: /use_sim_time is false, so it runs in real time (~real_time_factor %g '
                          'ignored)', cfg['real_time_factor'])
        self.clock = SimClock(self.step_s, real_time_factor=rtf, start_ns=to_ns(cfg['start_time']))
        self.schedules = {}
        for name in ('joint_state', 'imu', 'ground_truth', 'clock'):
            wanted = cfg[name + '_rate']
            schedule = self.schedules[name] = Schedule(wanted, self.step_s)
            if abs(schedule.rate_hz - wanted) > 1e-6 * wanted:
                rospy.logwarn('air2_sim: ~%s_rate %g Hz does not divide ~physics_rate %g Hz: publishing at %g Hz',
                              name, wanted, cfg['physics_rate'], schedule.rate_hz)
        self.imu_period = self.schedules['imu'].period_steps * self.step_s
        self._rng = np.random.default_rng(cfg['seed'])
        self._previous_velocity = None
        self.timeout_steps = int(round(cfg['command_timeout'] / self.step_s)) if cfg['command_timeout'] > 0 else 0
        self._last_wheel_command = [0] * 4   # step index of each wheel's latest speed command

        self._lock = threading.Lock()
        self._pending = {}
        self._warn = {kind: WallThrottle(2.0) for kind in ('bad', 'clipped', 'timeout')}

        self.joint_pub = publisher(self.tuning, 'joint_states', JointState, SIMULATOR_STALL_GUARD)
        self.imu_pub = publisher(self.tuning, 'imu', Imu, SIMULATOR_STALL_GUARD)
        self.truth_pub = publisher(self.tuning, GROUND_TRUTH_TOPIC, Odometry, SIMULATOR_STALL_GUARD)
        self.tf_pub = publisher(self.tuning, '/tf', TFMessage, SIMULATOR_STALL_GUARD) if cfg['publish_tf'] else None
        self.marker_pub = rospy.Publisher(TANK_MARKER_TOPIC, Marker, queue_size=1, latch=True)
        self.clock_pub = None
        self._set_time = None
        if use_sim_time:
            self.clock_pub = publisher(self.tuning, '/clock', Clock, SIMULATOR_STALL_GUARD)
            self._set_time = take_over_clock(self.tuning)
        self.subscribers = []
        for i, wheel in enumerate(WHEELS):
            for kind, pattern in (('wheel', WHEEL_COMMAND), ('steer', STEER_COMMAND)):
                self.subscribers.append(rospy.Subscriber(
                    pattern % wheel, Float64, self._on_command, callback_args=(kind, i), queue_size=1,
                    tcp_nodelay=True))

    # --- commands (callbacks only hand over; the stepping loop applies) ----------------------------
    def _on_command(self, msg, key):
        with self._lock:
            self._pending[key] = msg.data

    def _apply_commands(self, step):
        with self._lock:
            pending, self._pending = self._pending, {}
        rospy = self._rospy
        for (kind, i), value in pending.items():
            topic = (WHEEL_COMMAND if kind == 'wheel' else STEER_COMMAND) % WHEELS[i]
            if not math.isfinite(value):
                if self._warn['bad']():
                    rospy.logwarn('air2_sim: ignored the non-finite command %r on %s', value, topic)
                continue
            if kind == 'wheel':
                applied = self.plant.command_wheel_speed(i, value)
                self._last_wheel_command[i] = step
            else:
                applied = self.plant.command_steering(i, value)
            if applied != value and self._warn['clipped']():
                rospy.logwarn('air2_sim: %s = %g is outside the joint\'s limits: clipped to %g', topic, value,
                              applied)
        if self.timeout_steps:
            for i in range(4):
                if self.plant.wheel_speeds[i] != 0.0 and step - self._last_wheel_command[i] > self.timeout_steps:
                    self.plant.command_wheel_speed(i, 0.0)
                    if self._warn['timeout']():
                        rospy.logwarn('air2_sim: no command on %s for %g s: wheel stopped and held',
                                      WHEEL_COMMAND % WHEELS[i], self.cfg['command_timeout'])

    # --- outputs ------------------------------------------------------------------------------------
    def _now(self):
        return stamp(self.clock.now_ns) if self.use_sim_time else self._rospy.get_rostime()

    def publish_clock(self):
        t = stamp(self.clock.now_ns)
        if self._set_time is not None:
            self._set_time(t)
        self.clock_pub.publish(self._msgs['Clock'](clock=t))

    def publish_joint_states(self, t):
        positions, velocities = self.plant.joint_states()
        msg = self._msgs['JointState']()
        msg.header.stamp = t
        msg.name = list(JOINT_NAMES)
        msg.position = positions
        msg.velocity = velocities
        self.joint_pub.publish(msg)

    def publish_imu(self, t):
        _, orientation, linear, angular = self.plant.base_state()
        previous = linear if self._previous_velocity is None else self._previous_velocity
        self._previous_velocity = linear
        rotation = self.plant.rotation(orientation)
        gyro, accel = imu_reading(rotation, linear, previous, self.imu_period, angular, self.cfg['gravity'])
        gyro = gyro + self._rng.normal(0.0, self.cfg['imu_gyro_noise'], 3)
        accel = accel + self._rng.normal(0.0, self.cfg['imu_accel_noise'], 3)
        msg = self._msgs['Imu']()
        msg.header.stamp = t
        msg.header.frame_id = self.cfg['base_frame']
        o = msg.orientation
        o.x, o.y, o.z, o.w = orientation
        msg.orientation_covariance = covariance(1e-6)
        v = msg.angular_velocity
        v.x, v.y, v.z = gyro
        msg.angular_velocity_covariance = covariance(self.cfg['imu_gyro_noise'])
        a = msg.linear_acceleration
        a.x, a.y, a.z = accel
        msg.linear_acceleration_covariance = covariance(self.cfg['imu_accel_noise'])
        self.imu_pub.publish(msg)

    def publish_ground_truth(self, t):
        position, orientation, linear, angular = self.plant.base_state()
        body_linear, body_angular = body_twist(self.plant.rotation(orientation), linear, angular)
        msg = self._msgs['Odometry']()
        msg.header.stamp = t
        msg.header.frame_id = self.cfg['world_frame']
        msg.child_frame_id = self.cfg['base_frame']
        pose = msg.pose.pose
        pose.position.x, pose.position.y, pose.position.z = position
        pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w = orientation
        twist = msg.twist.twist
        twist.linear.x, twist.linear.y, twist.linear.z = body_linear
        twist.angular.x, twist.angular.y, twist.angular.z = body_angular
        self.truth_pub.publish(msg)
        if self.tf_pub is not None:
            tf = self._msgs['TransformStamped']()
            tf.header = msg.header
            tf.child_frame_id = msg.child_frame_id
            tf.transform.translation.x, tf.transform.translation.y, tf.transform.translation.z = position
            tf.transform.rotation = pose.orientation
            self.tf_pub.publish(self._msgs['TFMessage'](transforms=[tf]))

    def publish_tank_marker(self):
        marker = self._msgs['Marker']()
        marker.header.frame_id = self.cfg['world_frame']
        marker.ns, marker.id = 'tank', 0
        marker.type, marker.action = marker.SPHERE, marker.ADD
        marker.pose.orientation.w = 1.0
        marker.scale.x = marker.scale.y = marker.scale.z = 2.0 * self.cfg['tank_radius']
        marker.color.r, marker.color.g, marker.color.b, marker.color.a = 0.85, 0.85, 0.8, 0.6
        self.marker_pub.publish(marker)

    # --- the loop -----------------------------------------------------------------------------------
    def run(self):
        rospy = self._rospy
        cfg = self.cfg
        rospy.loginfo('air2_sim: tank %.1f m across, start at latitude %g deg, adhesion %s; physics %g Hz; '
                      'joint_states %g Hz, imu %g Hz (noise %g rad/s, %g m/s^2), ground truth %g Hz; %s',
                      2 * cfg['tank_radius'], cfg['start_latitude'],
                      ('F0 %g N per wheel' % cfg['adhesion_peak_force']) if cfg['adhesion'] else 'OFF',
                      cfg['physics_rate'], self.schedules['joint_state'].rate_hz, self.schedules['imu'].rate_hz,
                      cfg['imu_gyro_noise'], cfg['imu_accel_noise'], self.schedules['ground_truth'].rate_hz,
                      ('sim time: /clock at %g Hz, real-time factor %s' % (
                          self.schedules['clock'].rate_hz,
                          self.clock.real_time_factor if self.clock.pacing else 'unlimited'))
                      if self.use_sim_time else 'wall time, real time')
        if self.use_sim_time:
            self.publish_clock()      # before the first step, so nodes waiting for time start
        self.publish_tank_marker()
        outputs = [(self.schedules['joint_state'], self.publish_joint_states),
                   (self.schedules['imu'], self.publish_imu),
                   (self.schedules['ground_truth'], self.publish_ground_truth)]
        t = self._now()
        for _, publish in outputs:
            publish(t)
        self.clock.reset(self.clock.start_ns)   # pace from now, not from construction
        wall0, cpu0 = time.monotonic(), time.process_time()
        try:
            self._loop(outputs)
        finally:
            wall, cpu = time.monotonic() - wall0, time.process_time() - cpu0
            sim = self.clock.step_index * self.step_s
            rospy.loginfo('air2_sim: ran %.3f s simulated in %.3f s wall (real-time factor %.2f), CPU %.3f s '
                          '(%.3f s per simulated s), %d pacing overruns', sim, wall,
                          sim / wall if wall > 0 else math.inf, cpu, cpu / sim if sim > 0 else 0.0,
                          self.clock.overruns)

    def _loop(self, outputs):
        rospy = self._rospy
        clock_schedule = self.schedules['clock']
        plant, clock = self.plant, self.clock
        while not rospy.is_shutdown():
            self._apply_commands(clock.step_index)
            plant.step()
            k = clock.tick()
            if self.clock_pub is not None and clock_schedule.due(k):
                self.publish_clock()
            due = [publish for schedule, publish in outputs if schedule.due(k)]
            if due:
                t = self._now()
                for publish in due:
                    publish(t)

    def close(self):
        self.plant.close()


def main(argv=None):
    run_simulator('air2_sim', PARAMS, Air2Sim, argv)


if __name__ == '__main__':
    main()
