"""The chapter's PID and fuzzy servo servers on ROS 2: rclpy nodes ``TutorialServer`` (action ``pid_control``,
Tutorial) and ``FuzzyServer`` (``fuzzy_control``, FuzzyControl), the same controller (``servo.control``),
laws, params, topics and goal rules as the rospy nodes (``ros1.servo.pid_node``, ``ros1.servo.fuzzy_node``), on the
rclpy adapter of the goal lifecycle (``ros2.control_server``: what differs from ROS 1 is said there)::

    python -m tutorial_controller.ros2.servo.server pid --ros-args -p use_sim_time:=true
    python -m tutorial_controller.ros2.servo.server fuzzy --ros-args -p use_sim_time:=true

The PID's gains are live parameters (the ROS 2 stand-in for dynamic_reconfigure): ``kp``, ``ki`` and ``kd``
set at run time (``set_parameters``) are judged by their specs (a refused value leaves the gains as they
are, with the spec's reason in the reply) and taken without a bump (``pid_params.retune``); every other
parameter is read once, as on ROS 1.

:ROS Parameters:
    ``~rate`` (float, 100.0): control rate, Hz (ROS time), within [1, 1000].
    ``~liveness_timeout`` (float, 2.0): wall s; a goal is ABORTED when ROS time or the encoder makes no
    progress for that long.
    ``~realtime_priority`` (int, 0): 1-99 puts every thread of the server on SCHED_RR at that priority.
    ``~transport_tuning`` (bool, true): the control thread takes /clock through rclpy's internals
    (``ros2.tuning``); false: public API only, the same behaviour at more CPU.
    ``~joint_name`` (str, 'servo_joint'), ``~position_limits`` ([float, float], [-pi, pi]),
    ``~sensor_timeout`` (float, 0.5), ``~goal_tolerance`` (float, 0.0), ``~settle_time`` (float, 0.5): as
    ``ros1.servo.server``'s.
    ``use_sim_time`` (bool, false): ROS 2's own switch; true runs the control on /clock.
    PID: ``~command_mode`` (str, 'velocity'), ``~kp`` (1.5), ``~ki`` (0.1), ``~kd`` (0.0), ``~output_min``
    (-pi), ``~output_max`` (pi), ``~anti_windup`` ('clamp'), ``~tracking_gain`` (1.0), ``~derivative_on``
    ('error'), ``~derivative_filter`` (0.0), ``~gain_transfer_time`` (0.5): as ``ros1.servo.pid_node``'s.
    Fuzzy: ``~command_mode`` (str, 'position'), ``~definition`` (str, ''), ``~out_of_range`` (str, 'zero'),
    ``~gain`` (float, the definition's), ``~output_min`` / ``~output_max`` (float, the definition's): as
    ``ros1.servo.fuzzy_node``'s.

:Subscribed topics: ``/sensor/encoder/servo`` (sensor_msgs/JointState; best effort, so a reliable or a
    best-effort writer serves it; on sim time with ``~transport_tuning`` the control thread takes its
    newest message before each step, else the executor: ``ros2.clock_feed.sensor_reader``).
:Published topics: ``/motor/servo`` (std_msgs/Float64), ``/control/error`` (geometry_msgs/Vector3: x
    setpoint, y feedback, z error, every step).
"""
import sys

from geometry_msgs.msg import Vector3
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64
from tutorial_controller_interfaces.action import FuzzyControl, Tutorial

from tutorial_controller.control.server_params import SERVER_PARAMS
from tutorial_controller.joint_state import JointStateReader, read_joint
from tutorial_controller.params import TUNING_PARAM
from tutorial_controller.ros2 import qos
from tutorial_controller.ros2.clock_feed import sensor_reader, step_waiter
from tutorial_controller.ros2.control_server import Ros2ControlServer, run_server
from tutorial_controller.ros2.params import declare
from tutorial_controller.servo import fuzzy_settings
from tutorial_controller.servo.control import COMMAND_TOPIC, ENCODER_TOPIC, ERROR_TOPIC, SERVO_SETTINGS, ServoControl
from tutorial_controller.servo.pid_params import GAINS, PID_PARAMS, check_output_limits, gains_text, make_law, retune
from tutorial_controller.sim.throttle import WallThrottle


WARN_PERIOD_S = 5.0   # wall s between repeated warnings about bad encoder messages

SERVO_PARAMS = SERVER_PARAMS + [TUNING_PARAM] + SERVO_SETTINGS
NODES = {'pid': 'TutorialServer', 'fuzzy': 'FuzzyServer'}


class Ros2ServoServer(object):
    """Runs ``law`` on the servo for each goal of ``action_name`` (see the module docstring)."""

    def __init__(self, node, action_name, action_type, law, settings, use_sim_time):
        self.law = law
        self._joint_name = settings['joint_name']
        self._joint_reader = JointStateReader([self._joint_name])
        self._warn_throttle = WallThrottle(WARN_PERIOD_S)
        self._waiter = step_waiter(node, int(round(1e9 / settings['rate'])), use_sim_time, settings['transport_tuning'])
        self.controller = ServoControl(law, settings, clock=self._waiter.time_s)
        take_encoder = sensor_reader(node, self._waiter, JointState, ENCODER_TOPIC, self._on_joint_state)
        self._command_pub = node.create_publisher(Float64, COMMAND_TOPIC, qos.sent_commands())
        self._error_pub = node.create_publisher(Vector3, ERROR_TOPIC, qos.readings())
        self.server = Ros2ControlServer(node, action_name, action_type, self.controller, self._send, settings,
                                        self._waiter, '%.0f Hz, %s commands, %s' % (
                                            settings['rate'], settings['command_mode'], self._waiter.path),
                                        take_encoder)

    def start(self):
        self.server.start()

    def stop(self):
        self.server.stop()

    # --- encoder (the control thread or the executor's: ``sensor_reader``; only the readings' leaf lock) ---
    def _on_joint_state(self, msg, arrived_s, arrived_wall):
        position, problem = read_joint(msg.name, msg.position, self._joint_name, self._joint_reader)
        if problem:
            if self._warn_throttle():
                self.server.log_line('warning', problem)
            return
        self.controller.readings.put('position', position, arrived_s, arrived_wall)

    # --- the control thread -----------------------------------------------------------------------
    def _send(self, output):
        self._command_pub.publish(Float64(data=float(output.command)))
        if output.error is not None:
            x, y, z = output.error
            self._error_pub.publish(Vector3(x=float(x), y=float(y), z=float(z)))

    # --- live gains (the executor's thread, after the specs accepted them) ---------------------------
    def retune(self, parameters):
        requested = {p.name: p.value for p in parameters if p.name in GAINS}
        if not requested:
            return
        with self.server.lock:
            changed, error = retune(self.law, requested)
        if error is not None:
            self.server.log_line('error', 'gains not changed: %s' % error)
        elif changed:
            self.server.log_line('info', gains_text(self.law))


def build_pid(node, use_sim_time):
    settings = check_output_limits(declare(node, PID_PARAMS + SERVO_PARAMS, dynamic=GAINS))
    servo = Ros2ServoServer(node, 'pid_control', Tutorial, make_law(settings), settings, use_sim_time)
    node.add_post_set_parameters_callback(servo.retune)
    return servo


def build_fuzzy(node, use_sim_time):
    definition, settings = fuzzy_settings.load_settings(lambda specs: declare(node, specs), SERVO_PARAMS)
    law = fuzzy_settings.make_law(definition, settings)
    warning = fuzzy_settings.position_warning(settings)
    if warning:
        node.get_logger().warning(warning)
    servo = Ros2ServoServer(node, 'fuzzy_control', FuzzyControl, law, settings, use_sim_time)
    node.get_logger().info(fuzzy_settings.ready_text(definition, settings))
    return servo


def main(argv=None):
    argv = list(sys.argv if argv is None else argv)
    kind = argv.pop(1) if len(argv) > 1 and argv[1] in NODES else None
    if kind is None:
        sys.exit('usage: python -m tutorial_controller.ros2.servo.server {pid,fuzzy} [--ros-args ...]')
    run_server(NODES[kind], build_pid if kind == 'pid' else build_fuzzy, argv)


if __name__ == '__main__':
    main()
