"""AIR-2's scheduled fuzzy controllers as an ActionLib server (node ``air2_server``, action ``air2_control``).

The rospy wiring of ``goal_control.Air2Control`` (``motion_control.ScheduledFuzzyControl``: switcher,
stop-steer-drive sequencer and the three motion controllers of 8 fuzzy controllers each) on the package's
control server (``ros1.control_server``, the goal lifecycle's rospy adapter): odometry, IMU and joint states
into its readings, its wheel speeds and steering angles onto the wheels' and servos' command topics. A goal
is the chapter's xi_G (body x_dot, y_dot, theta_dot); it runs until preempted, as the chapter's servers do
(opt-in success with ``~goal_tolerance``). Its params, the controller and the sensor handling are
``air2.server_settings``' (the rclpy server, ``ros2.air2.server``, shares them).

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
    (``ros1.control_server.CONTROL_PARAMS``, documented in ``ros1.servo.server``); the liveness timeout watches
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
    ``~steer_tolerance`` (float, 0.03): rad within which a servo, and its command, count as steered.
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
import rospy
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64

from tutorial_controller import params as P
from tutorial_controller.air2.goal_control import SENSORS, Air2Control
from tutorial_controller.air2.kinematics import STEER_COMMAND, WHEEL_COMMAND, WHEELS
from tutorial_controller.air2.server_settings import ACTION_NAME, AIR2_SETTINGS, Air2Inputs, build_control  # noqa: F401
from tutorial_controller.msg import MotionControlAction
from tutorial_controller.ros1.control_server import CONTROL_PARAMS, WARN_PERIOD, ControlServer, ros_time_s
from tutorial_controller.ros1.node import read_private, run_node
from tutorial_controller.ros1.tuning import CONTROLLER_STALL_GUARD, Tuning, publisher


SERVER_PARAMS = CONTROL_PARAMS + AIR2_SETTINGS


class Air2ControlServer(object):
    """The action server; see the module docstring: AIR-2's goal control, its publishers and sensor
    subscriptions around a ``ControlServer``."""

    def __init__(self, settings):
        try:
            control = build_control(settings)
        except (ValueError, OSError) as error:
            raise P.ParamError(str(error))
        names = [rospy.resolve_name(key) for key in SENSORS]
        tuning = Tuning(settings['transport_tuning'])
        goal_control = Air2Control(control, settings, ros_time_s, names)
        self._inputs = Air2Inputs(goal_control.readings, settings)
        guard = CONTROLLER_STALL_GUARD
        self._wheel_pubs = [publisher(tuning, WHEEL_COMMAND % w, Float64, guard) for w in WHEELS]
        self._steer_pubs = [publisher(tuning, STEER_COMMAND % w, Float64, guard) for w in WHEELS]
        self.server = ControlServer(ACTION_NAME, MotionControlAction, goal_control, self._send, settings, tuning,
                                    '%.0f Hz, 3 motion controllers x 8 fuzzy controllers' % settings['rate'])
        for key, msg_class, callback, queue_size in (('odom', Odometry, self._on_odometry, 1),
                                                     ('imu', Imu, self._on_imu, 10),
                                                     ('joint_states', JointState, self._on_joint_states, 1)):
            rospy.Subscriber(key, msg_class, callback, queue_size=queue_size, tcp_nodelay=True)

    def start(self):
        self.server.start()

    # --- sensors (their own threads; only leaf locks) ---------------------------------------------
    def _on_odometry(self, msg):
        twist = msg.twist.twist
        self._warn(self._inputs.odometry((twist.linear.x, twist.linear.y, twist.angular.z), ros_time_s()))

    def _on_imu(self, msg):
        self._warn(self._inputs.imu(msg.header.stamp.to_sec(), msg.angular_velocity.z, ros_time_s()))

    def _on_joint_states(self, msg):
        self._warn(self._inputs.joint_states(msg.name, msg.position, msg.velocity, ros_time_s()))

    def _warn(self, problem):
        if problem:
            rospy.logwarn_throttle(WARN_PERIOD, '%s: %s' % (rospy.get_name(), problem))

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
