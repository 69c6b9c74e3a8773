"""AIR-2's scheduled fuzzy controllers on ROS 2 (rclpy node ``air2_server``, action ``air2_control``,
MotionControl): the same controller (``air2.goal_control``, ``air2.server_settings``), params, relative
topics and goal rules as the rospy node (``ros1.air2.server``), on the rclpy adapter of the goal lifecycle
(``ros2.control_server``: what differs from ROS 1 is said there). Start it in the robot's namespace::

    python -m tutorial_controller.ros2.air2.server --ros-args -r __ns:=/air2 -p use_sim_time:=true

:ROS Parameters:
    ``~rate`` (float, 100.0), ``~liveness_timeout`` (float, 2.0), ``~realtime_priority`` (int, 0),
    ``~transport_tuning`` (bool, true): /clock through rclpy's internals (``ros2.tuning``); false: public API only.
    ``~feedback_rate`` (float, 20.0), ``~sensor_timeout`` (float, 0.5), ``~linear_threshold`` (float, 0.002),
    ``~angular_threshold`` (float, 0.005), ``~max_linear_speed`` (float, 0.1), ``~max_angular_speed`` (float,
    0.2), ``~max_wheel_speed`` (float, 4.0), ``~wheel_radius`` (float, 0.05), ``~half_span`` (float, 0.18),
    ``~stop_speed`` (float, 0.05), ``~stop_timeout`` (float, 1.0), ``~steer_tolerance`` (float, 0.03),
    ``~resteer_threshold`` (float, 0.05), ``~imu_time_constant`` (float, 0.5), ``~wheel_definition``,
    ``~steering_definition`` (str, the package's config/fuzzy definitions), ``~goal_tolerance`` (float, 0.0),
    ``~settle_time`` (float, 1.0): as ``ros1.air2.server``'s.
    ``~gains.linear.wheel`` (float, 0.03), ``~gains.linear.steering`` (float, 0.03),
    ``~gains.orientation.wheel`` (float, 0.004), ``~gains.orientation.steering`` (float, 0.03),
    ``~gains.free.wheel`` (float, 0.03), ``~gains.free.steering`` (float, 0.03): the per-mode law gains, one
    nested parameter each (ROS 1's gains mapping; a params file writes them as that mapping,
    ``gains: {linear: {wheel: 0.03, ...}}``), each > 0; the defaults are config/air2_control.yaml's tuned gains.
    ``use_sim_time`` (bool, false): ROS 2's own switch; true runs the control on /clock.

:Subscribed topics: ``odom`` (nav_msgs/Odometry), ``imu`` (sensor_msgs/Imu), ``joint_states``
    (sensor_msgs/JointState).
:Published topics: ``<wheel>_wheel/command``, ``<wheel>_steer/command`` (std_msgs/Float64).
"""
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64
from tutorial_controller_interfaces.action import MotionControl

from tutorial_controller import params as P
from tutorial_controller.air2.goal_control import SENSORS, Air2Control
from tutorial_controller.air2.kinematics import STEER_COMMAND, WHEEL_COMMAND, WHEELS
from tutorial_controller.air2.motion_control import MOTION_MODES
from tutorial_controller.air2.server_settings import ACTION_NAME, AIR2_SETTINGS, Air2Inputs, build_control, tuned_gains
from tutorial_controller.control.server_params import SERVER_PARAMS
from tutorial_controller.ros2 import qos
from tutorial_controller.ros2.clock_feed import step_waiter
from tutorial_controller.ros2.control_server import Ros2ControlServer, run_server
from tutorial_controller.ros2.params import declare
from tutorial_controller.sim.throttle import WallThrottle


WARN_PERIOD_S = 5.0   # wall s between repeated warnings about bad sensor messages


GAIN_PARTS = ('wheel', 'steering')


def _tuned(mode, part):
    return P.Lazy(lambda: float(tuned_gains()[mode][part]))


# ROS 1's ~gains mapping as one nested ROS 2 parameter per gain (a parameter holds no mapping)
GAIN_PARAMS = [P.Param('gains.%s.%s' % (mode, part), _tuned(mode, part), float, P.positive,
                       'the %s law gain of the %s motion controller' % (part, mode))
               for mode in MOTION_MODES for part in GAIN_PARTS]
NODE_PARAMS = SERVER_PARAMS + [P.TUNING_PARAM] + [spec for spec in AIR2_SETTINGS if spec.name != 'gains'] + GAIN_PARAMS


def nested_gains(settings):
    """The ``gains.<mode>.<part>`` values as the mapping the controllers take (ROS 1's ``~gains``)."""
    return {mode: {part: settings.pop('gains.%s.%s' % (mode, part)) for part in GAIN_PARTS} for mode in MOTION_MODES}


class Ros2Air2Server(object):
    def __init__(self, node, settings, use_sim_time):
        settings = dict(settings)
        settings['gains'] = nested_gains(settings)
        try:
            control = build_control(settings)
        except (ValueError, OSError) as error:
            raise P.ParamError(str(error))
        names = [node.resolve_topic_name(key) for key in SENSORS]
        self._waiter = step_waiter(node, int(round(1e9 / settings['rate'])), use_sim_time, settings['transport_tuning'])
        goal_control = Air2Control(control, settings, self._waiter.time_s, names)
        self._inputs = Air2Inputs(goal_control.readings, settings)
        self._warn_throttle = WallThrottle(WARN_PERIOD_S)
        self._wheel_pubs = [node.create_publisher(Float64, WHEEL_COMMAND % w, qos.sent_commands()) for w in WHEELS]
        self._steer_pubs = [node.create_publisher(Float64, STEER_COMMAND % w, qos.sent_commands()) for w in WHEELS]
        self.server = Ros2ControlServer(node, ACTION_NAME, MotionControl, goal_control, self._send, settings,
                                        self._waiter, '%.0f Hz, 3 motion controllers x 8 fuzzy controllers'
                                        % settings['rate'])
        self._subscriptions = [
            node.create_subscription(Odometry, 'odom', self._on_odometry, qos.sensor_in()),
            node.create_subscription(Imu, 'imu', self._on_imu, qos.sensor_in(10)),   # ROS 1's queue of 10: the filter
            node.create_subscription(JointState, 'joint_states', self._on_joint_states, qos.sensor_in())]

    def start(self):
        self.server.start()

    def stop(self):
        self.server.stop()

    # --- sensors (the executor's thread; only leaf locks) ------------------------------------------
    def _on_odometry(self, msg):
        twist = msg.twist.twist
        self._warn(self._inputs.odometry((twist.linear.x, twist.linear.y, twist.angular.z), self._waiter.time_s()))

    def _on_imu(self, msg):
        stamp = msg.header.stamp
        self._warn(self._inputs.imu(stamp.sec + 1e-9 * stamp.nanosec, msg.angular_velocity.z, self._waiter.time_s()))

    def _on_joint_states(self, msg):
        self._warn(self._inputs.joint_states(msg.name, msg.position, msg.velocity, self._waiter.time_s()))

    def _warn(self, problem):
        if problem and self._warn_throttle():
            self.server.log_line('warning', problem)

    # --- the control thread -----------------------------------------------------------------------
    def _send(self, output):
        if output.steering is not None:
            for pub, value in zip(self._steer_pubs, output.steering):
                pub.publish(Float64(data=float(value)))
        for pub, value in zip(self._wheel_pubs, output.wheel_speeds):
            pub.publish(Float64(data=float(value)))


def build(node, use_sim_time):
    return Ros2Air2Server(node, declare(node, NODE_PARAMS), use_sim_time)


def main(argv=None):
    run_server('air2_server', build, argv)


if __name__ == '__main__':
    main()
