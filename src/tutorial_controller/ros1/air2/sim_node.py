"""The AIR-2 simulator node (``air2_sim``): the robot on its spherical tank in PyBullet, as a ROS node.

All topic names are relative: the launch file pushes the robot's namespace (``/air2``). The simulation
itself (the loop, the sensor models, the command timeout) is ``air2.simulation``, shared with the rclpy
node; this module is its rospy transport.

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
import rospy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker

from tutorial_controller.air2 import messages
from tutorial_controller.air2.kinematics import STEER_COMMAND, WHEEL_COMMAND, WHEELS
from tutorial_controller.air2.plant import PHYSICAL_PARAMS  # noqa: F401 (the node's specs, with NODE_PARAMS)
from tutorial_controller.air2.simulation import GROUND_TRUTH_TOPIC, NODE_PARAMS
from tutorial_controller.air2.simulation import PARAMS as SIMULATION_PARAMS  # noqa: F401
from tutorial_controller.air2.simulation import TANK_MARKER_TOPIC, Air2Simulation
from tutorial_controller.params import documented
from tutorial_controller.ros1.simulator import RospyLog, run_simulator, stamp
from tutorial_controller.ros1.tuning import SIMULATOR_STALL_GUARD, TUNING_PARAM, Tuning, publisher
from tutorial_controller.ros1.tuning.clock import take_over_clock


PARAMS = SIMULATION_PARAMS + [TUNING_PARAM]

if __doc__:   # absent under python -OO
    __doc__ += documented(PARAMS)


class Air2Sim(object):
    def __init__(self, cfg, use_sim_time):
        self.cfg = cfg
        self.tuning = Tuning(cfg['transport_tuning'])
        self.log = RospyLog(rospy)
        self.sim = Air2Simulation(cfg, use_sim_time, self.log)
        self.plant, self.clock = self.sim.plant, self.sim.clock
        self.outputs = messages.SimOutputs(self.sim, dict(
            JointState=JointState, Imu=Imu, Odometry=Odometry, TransformStamped=TransformStamped,
            TFMessage=TFMessage, Marker=Marker), dict(
            joint_states=publisher(self.tuning, 'joint_states', JointState, SIMULATOR_STALL_GUARD),
            imu=publisher(self.tuning, 'imu', Imu, SIMULATOR_STALL_GUARD),
            ground_truth=publisher(self.tuning, GROUND_TRUTH_TOPIC, Odometry, SIMULATOR_STALL_GUARD),
            tf=publisher(self.tuning, '/tf', TFMessage, SIMULATOR_STALL_GUARD) if cfg['publish_tf'] else None,
            marker=rospy.Publisher(TANK_MARKER_TOPIC, Marker, queue_size=1, latch=True)), stamp)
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

    def _on_command(self, msg, key):
        self.sim.hand_over(key, msg.data)

    def publish_clock(self, ns):
        t = stamp(ns)
        if self._set_time is not None:
            self._set_time(t)
        self.clock_pub.publish(Clock(clock=t))

    def run(self):
        self.sim.run(lambda: not rospy.is_shutdown(), self.publish_clock, self.outputs.tank_marker,
                     self.outputs.scheduled(), lambda: rospy.get_rostime().to_nsec())

    def close(self):
        self.sim.close()
        self.log.flush()


def main(argv=None):
    run_simulator('air2_sim', PARAMS, Air2Sim, argv)


if __name__ == '__main__':
    main()
