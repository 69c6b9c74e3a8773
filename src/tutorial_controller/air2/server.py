"""AIR-2's scheduled fuzzy controllers as an ActionLib server (node ``air2_server``, action ``air2_control``).

The rospy wiring of ``goal_control.Air2Control`` (``motion_control.ScheduledFuzzyControl``: switcher,
stop-steer-drive sequencer and the three motion controllers of 8 fuzzy controllers each) on the package's
control server (``ros.control_server``, the goal lifecycle's rospy adapter): odometry, IMU and joint states
into its readings, its wheel speeds and steering angles onto the wheels' and servos' command topics. A goal
is the chapter's xi_G (body x_dot, y_dot, theta_dot); it runs until preempted, as the chapter's servers do
(opt-in success with ``~goal_tolerance``).

A new goal preempts the running one within one control period. Because the control state (sequencer phase,
servo commands) lives on across goals, a new goal at any moment, mid-steering included, continues from
where the actuators are: the wheels only drive once every servo is at the new goal's angle. Every goal ends
in a terminal state with a reason:

* aborted: a non-finite goal or one beyond ``~max_linear_speed``/``~max_angular_speed``; odometry, IMU or
  joint_states older than ``~sensor_timeout`` (at the start or at any step); the server shutting down;
* preempted: by a new goal, or canceled (the wheels are stopped);
* succeeded (opt-in): every commanded component within ``~goal_tolerance`` (a fraction of it) of the
  feedback for ``~settle_time``.

Every end but a preemption by a new goal stops the wheels (speed 0, which the simulator holds) and holds
the servos at their last commands.

A ROS time jump back (a simulator restart) aborts the active goal ("ROS time jumped back ..."), stops the
wheels, and the next goal starts a new world from its measured steering (sequencer and motion controllers
reset); readings received before the jump are dropped, so a new goal waits for fresh ones, and new goals on
the new clock are taken.

:ROS Parameters:
    ``~rate``, ``~liveness_timeout``, ``~realtime_priority``, ``~transport_tuning``: every control server's
    (``ros.control_server.CONTROL_PARAMS``, documented in ``servo.server``); the liveness timeout watches
    ROS time and each of odom, imu, joint_states.
    ``~feedback_rate`` (float, 20.0): action feedback messages per second (a change of mode or phase is
    sent at once); 0: every control step, which costs the server CPU for no reader (docs/benchmarks.md).
    ``~sensor_timeout`` (float, 0.5): s of silence of odom, imu or joint_states that aborts the goal.
    ``~linear_threshold`` (float, 0.002), ``~angular_threshold`` (float, 0.005): m/s, rad/s above which
    the switcher counts a component as commanded.
    ``~max_linear_speed`` (float, 0.1), ``~max_angular_speed`` (float, 0.2): m/s, rad/s; goals beyond
    are aborted (the chapter's inspection speeds; the first AIR was capped at 0.1 m/s).
    ``~max_wheel_speed`` (float, 4.0): rad/s, wheel commands are clamped to it (the URDF's limit).
    ``~wheel_radius`` (float, 0.05), ``~half_span`` (float, 0.18): m, the kinematics
    (``kinematics.GEOMETRY_PARAMS``; the launch file loads config/air2.yaml, as for the simulator).
    ``~stop_speed`` (float, 0.05): rad/s below which a wheel counts as stopped.
    ``~stop_timeout`` (float, 1.0): s after which wheels commanded to 0 count as stopped even if an
    encoder still reads a speed (a wheel spinning off the surface must not block the sequence); 0: never.
    ``~steer_tolerance`` (float, 0.03): rad within which a servo counts as steered.
    ``~resteer_threshold`` (float, 0.05): rad of steering change made while driving.
    ``~imu_time_constant`` (float, 0.5): s, low-pass filter of the IMU's theta_dot.
    ``~wheel_definition``, ``~steering_definition`` (str, config/fuzzy/air2_wheel_speed.yaml,
    config/fuzzy/air2_steering.yaml): the fuzzy definitions, YAML, fuzzylite .fll (QtFuzzyLite), MATLAB .fis
    or IEC 61131-7 .fcl.
    ``~gains`` (dict, the tuned gains of config/air2_control.yaml): per mode, ``{wheel: g, steering: g}``
    replacing a definition's law gain ({}: the definitions' own law gains).
    ``~goal_tolerance`` (float, 0.0): fraction of each commanded component; > 0 enables success once the
    feedback stays within it for ``~settle_time`` (float, 1.0, s). 0: run until preempted.

:Subscribed topics:
    ``odom`` (nav_msgs/Odometry): body velocities from the encoders (the odometry node).
    ``imu`` (sensor_msgs/Imu): angular_velocity.z is theta_dot.
    ``joint_states`` (sensor_msgs/JointState): steering angles and rates, wheel speeds.
:Published topics:
    ``<wheel>_wheel/command``, ``<wheel>_steer/command`` (std_msgs/Float64), wheel = front, rear, left,
    right: wheel speeds (rad/s) and steering angles (rad).
:Action: ``air2_control`` (MotionControl): goal xi_G, feedback xi_R (the active controller's feedback),
    mode, phase and per-wheel set-points, result ``ok``.
"""
import math
import threading

import rospy
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64

from tutorial_controller import params as P
from tutorial_controller.air2 import motion_control as mc
from tutorial_controller.air2.filters import LowPass, SampleClock
from tutorial_controller.air2.kinematics import (GEOMETRY_PARAMS, STEER_COMMAND, STEER_JOINTS, WHEEL_COMMAND,
                                                 WHEEL_JOINTS, WHEELS, CrossKinematics)
from tutorial_controller.air2.sequencer import StopSteerDrive
from tutorial_controller.air2.goal_control import SENSORS, Air2Control
from tutorial_controller.air2.switcher import Switcher
from tutorial_controller.joint_state import JointStateError, JointStateReader
from tutorial_controller.resources import package_file
from tutorial_controller.ros.control_server import CONTROL_PARAMS, WARN_PERIOD, ControlServer
from tutorial_controller.ros.node import read_private, run_node
from tutorial_controller.ros.tuning import CONTROLLER_STALL_GUARD, publisher

ACTION_NAME = 'air2_control'
CONTROL_CONFIG = package_file('config', 'air2_control.yaml')


def tuned_gains(path=CONTROL_CONFIG):
    """The per-mode law gains tuned for the shipped definitions (config/air2_control.yaml's ``gains``)."""
    import yaml
    with open(path) as config:
        return yaml.safe_load(config)['gains']


def _is_file(value):
    import os
    return None if os.path.isfile(value) else 'no such file'


def _is_gains(value):
    if not isinstance(value, dict):
        return 'must be a mapping mode -> {wheel: gain, steering: gain}'
    for mode, gains in value.items():
        if mode not in mc.MOTION_MODES or not isinstance(gains, dict) or set(gains) - {'wheel', 'steering'}:
            return 'entry %r: expected one of %s -> {wheel: g, steering: g}' % (mode, ', '.join(mc.MOTION_MODES))
        for gain in gains.values():
            if isinstance(gain, bool) or not isinstance(gain, (int, float)) or not (math.isfinite(gain) and gain > 0):
                return 'entry %r: gains must be finite numbers > 0' % mode
    return None


SERVER_PARAMS = CONTROL_PARAMS + [
    P.Param('feedback_rate', 20.0, float, P.non_negative, 'action feedback per s; 0: every step'),
    P.Param('sensor_timeout', 0.5, float, P.positive, 's of sensor silence that aborts a goal'),
    P.Param('linear_threshold', 0.002, float, P.positive, 'm/s'),
    P.Param('angular_threshold', 0.005, float, P.positive, 'rad/s'),
    P.Param('max_linear_speed', 0.1, float, P.positive, 'm/s'),
    P.Param('max_angular_speed', 0.2, float, P.positive, 'rad/s'),
    P.Param('max_wheel_speed', 4.0, float, P.positive, 'rad/s'),
    P.Param('stop_speed', 0.05, float, P.positive, 'rad/s'),
    P.Param('stop_timeout', 1.0, float, P.non_negative, 's; 0: wait for the encoders for ever'),
    P.Param('steer_tolerance', 0.03, float, P.positive, 'rad'),
    P.Param('resteer_threshold', 0.05, float, P.positive, 'rad'),
    P.Param('imu_time_constant', 0.5, float, P.positive, 's'),
    P.Param('wheel_definition', package_file('config', 'fuzzy', 'air2_wheel_speed.yaml'), str, _is_file),
    P.Param('steering_definition', package_file('config', 'fuzzy', 'air2_steering.yaml'), str, _is_file),
    P.Param('gains', P.Lazy(tuned_gains), dict, _is_gains, 'mode -> {wheel, steering} law gains'),
    P.Param('goal_tolerance', 0.0, float, P.non_negative, 'fraction of the set-point; 0: until preempted'),
    P.Param('settle_time', 1.0, float, P.non_negative, 's'),
] + GEOMETRY_PARAMS


def build_control(settings):
    """The pure controller from validated settings (also used by the bench)."""
    kinematics = CrossKinematics(settings['half_span'], settings['wheel_radius'])
    switcher = Switcher(settings['linear_threshold'], settings['angular_threshold'],
                        settings['max_linear_speed'], settings['max_angular_speed'])
    sequencer = StopSteerDrive(settings['stop_speed'], settings['steer_tolerance'], settings['resteer_threshold'],
                               settings['stop_timeout'])
    return mc.build(kinematics, switcher, sequencer, settings['wheel_definition'],
                    settings['steering_definition'], settings['gains'], settings['max_wheel_speed'])


class Air2ControlServer(ControlServer):
    """The action server; see the module docstring."""

    def __init__(self, settings):
        from tutorial_controller.msg import MotionControlAction
        try:
            control = build_control(settings)
        except (ValueError, OSError) as error:
            raise P.ParamError(str(error))
        names = [rospy.resolve_name(key) for key in SENSORS]
        goal_control = Air2Control(control, settings, lambda: rospy.get_rostime().to_sec(), names)
        ControlServer.__init__(self, ACTION_NAME, MotionControlAction, goal_control, self._send, settings,
                               '%.0f Hz, 3 motion controllers x 8 fuzzy controllers' % settings['rate'])
        self._readings = goal_control.readings
        self._imu_lock = threading.Lock()      # leaf lock of the IMU filter's state
        self._imu_filter = LowPass(settings['imu_time_constant'])
        self._imu_clock = SampleClock()        # the filter's dt: header stamps, else reception times
        self._joint_reader = JointStateReader(STEER_JOINTS + WHEEL_JOINTS)
        guard = CONTROLLER_STALL_GUARD
        self._wheel_pubs = [publisher(self.tuning, WHEEL_COMMAND % w, Float64, guard) for w in WHEELS]
        self._steer_pubs = [publisher(self.tuning, STEER_COMMAND % w, Float64, guard) for w in WHEELS]
        for key, msg_class, callback, queue_size in (('odom', Odometry, self._on_odometry, 1),
                                                     ('imu', Imu, self._on_imu, 10),
                                                     ('joint_states', JointState, self._on_joint_states, 1)):
            rospy.Subscriber(key, msg_class, callback, queue_size=queue_size, tcp_nodelay=True)

    # --- sensors (their own threads; only leaf locks) ---------------------------------------------
    def _on_odometry(self, msg):
        twist = msg.twist.twist
        xi = (twist.linear.x, twist.linear.y, twist.angular.z)
        if not all(math.isfinite(v) for v in xi):
            rospy.logwarn_throttle(WARN_PERIOD, '%s: non-finite odometry %r ignored' % (rospy.get_name(), xi))
            return
        self._readings.put('odom', xi, rospy.get_rostime().to_sec())

    def _on_imu(self, msg):
        received = rospy.get_rostime().to_sec()
        with self._imu_lock:
            dt = self._imu_clock.step(msg.header.stamp.to_sec(), received)
            if dt is None:   # time jumped back: restart the filter
                self._imu_filter.reset()
                dt = 0.0
            value = self._imu_filter.update(msg.angular_velocity.z, dt)
        if value is None:
            rospy.logwarn_throttle(WARN_PERIOD, '%s: non-finite IMU theta_dot ignored' % rospy.get_name())
            return
        self._readings.put('imu', value, received)

    def _on_joint_states(self, msg):
        try:
            joints = self._joint_reader.read(msg.name, position=msg.position, velocity=msg.velocity)
        except JointStateError as error:
            rospy.logwarn_throttle(WARN_PERIOD, '%s: joint_states ignored: %s' % (rospy.get_name(), error))
            return
        steers = len(STEER_JOINTS)
        reading = (joints['position'][:steers], joints['velocity'][:steers], joints['velocity'][steers:])
        self._readings.put('joint_states', reading, rospy.get_rostime().to_sec())

    # --- the control thread -----------------------------------------------------------------------
    def _send(self, output):
        if output.steering is not None:
            for pub, value in zip(self._steer_pubs, output.steering):
                pub.publish(Float64(value))
        for pub, value in zip(self._wheel_pubs, output.wheel_speeds):
            pub.publish(Float64(value))


def make_server():
    server = Air2ControlServer(read_private(SERVER_PARAMS))
    server.start()
    return server


def main():
    run_node('air2_server', make_server)
