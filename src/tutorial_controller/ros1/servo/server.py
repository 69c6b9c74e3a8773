"""The servo's preemptible ActionLib server: any control law, any action with a ``position`` goal.

The chapter's ControllerServer, minus its control law: ``pid_node`` plugs in the PID law, ``fuzzy_node`` its
fuzzy law (any object with ``reset(measurement)`` and ``update(setpoint, measurement, dt) -> command``, see
``pid.py``). The servo's control (goal check, step, settle, safe command) is the pure
``servo.control.ServoControl``; this module wires it to rospy on the package's control server
(``ros1.control_server``): the encoder's JointState into its readings, its commands onto ``/motor/servo``
and ``/control/error``. A law's owner changes the law live under ``server.lock``.

Usage (in a node)::

    settings = read_private(SERVO_PARAMS + MY_LAW_PARAMS)
    server = ServoActionServer('pid_control', TutorialAction, law, settings)
    server.start()
    rospy.spin()

A new goal takes over within one control period (the stock ``SimpleActionServer`` execute-callback pattern
waits up to 0.1 s after a callback returns before it takes the next goal): the replaced one ends PREEMPTED
and the new setpoint's first command goes out at once. Every goal ends in a terminal state with a reason
text, and every end leaves the servo safe (``~command_mode`` velocity: 0; position: hold the measured
angle). A ROS time jump back (simulator restart) ends the active goal (ABORTED) and the server takes new
goals on the new clock.

:ROS Parameters:
    ``~rate`` (float, 100.0): control rate, Hz (ROS time), within [1, 1000].
    ``~liveness_timeout`` (float, 2.0): wall s; a goal is ABORTED when ROS time or the encoder makes
    no progress for that long (a dead simulator stops /clock: ROS time timeouts never fire).
    ``~realtime_priority`` (int, 0): 1-99 puts every thread of the server on SCHED_RR at that priority
    (ahead of every normally scheduled process: a goal flood on a busy machine does not delay the
    loop by the kernel's run queue); needs CAP_SYS_NICE or an rtprio limit, else one warning and normal
    scheduling; 0: normal scheduling.
    ``~transport_tuning`` (bool, true): rospy/actionlib transport tuning (``ros1.tuning``); false: public API
    only, the same behaviour at more CPU and latency.
    ``~joint_name`` (str, 'servo_joint'): joint to read in the JointState.
    ``~command_mode`` (str, 'velocity'): what /motor/servo means to the servo: 'velocity' (rad/s)
    or 'position' (rad); decides the safe command.
    ``~position_limits`` ([float, float], [-pi, pi]): goals outside are aborted.
    ``~sensor_timeout`` (float, 0.5): s of encoder silence that aborts the goal.
    ``~goal_tolerance`` (float, 0.0): rad; > 0 enables success once the error stays within it for
    ``~settle_time`` (float, 0.5, s). 0 = run until preempted (the chapter).

:Subscribed topics:
    ``/sensor/encoder/servo`` (sensor_msgs/JointState): the servo's angle.
:Published topics:
    ``/motor/servo`` (std_msgs/Float64): the command.
    ``/control/error`` (geometry_msgs/Vector3): x setpoint, y feedback, z error, every step.
:Action: ``<action_name>`` with goal ``position``, feedback ``position``, result ``ok``.
"""
import rospy
from geometry_msgs.msg import Vector3
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from tutorial_controller.joint_state import JointStateReader, read_joint
from tutorial_controller.ros1.control_server import CONTROL_PARAMS, WARN_PERIOD, ControlServer, ros_time_s
from tutorial_controller.ros1.tuning import CONTROLLER_STALL_GUARD, Tuning, publisher
from tutorial_controller.servo.control import COMMAND_TOPIC, ENCODER_TOPIC, ERROR_TOPIC, SERVO_SETTINGS, ServoControl


SERVO_PARAMS = CONTROL_PARAMS + SERVO_SETTINGS


class ServoActionServer(object):
    """Runs ``law`` on the servo for each goal of ``action_name`` (see the module docstring): the servo's
    controller, its publishers and encoder subscription around a ``ControlServer``."""

    def __init__(self, action_name, action_class, law, settings):
        self._joint_name = settings['joint_name']
        self._joint_reader = JointStateReader([self._joint_name])
        tuning = Tuning(settings['transport_tuning'])
        self.controller = ServoControl(law, settings, clock=ros_time_s)
        # A stalled subscriber cannot block the control step: tuned, its writes time out (the stall guard);
        # plain, rospy's queued publishers write from threads of their own.
        self._command_pub = publisher(tuning, COMMAND_TOPIC, Float64, CONTROLLER_STALL_GUARD)
        self._error_pub = publisher(tuning, ERROR_TOPIC, Vector3, CONTROLLER_STALL_GUARD)
        self.server = ControlServer(action_name, action_class, self.controller, self._send, settings, tuning,
                                    '%.0f Hz, %s commands' % (settings['rate'], settings['command_mode']))
        self.lock = self.server.lock
        rospy.Subscriber(ENCODER_TOPIC, JointState, self._on_joint_state, queue_size=1, tcp_nodelay=True)

    @property
    def law(self):
        return self.controller.law

    def start(self):
        self.server.start()

    # --- encoder (its own thread; only the readings' leaf lock) -----------------------------------
    def _on_joint_state(self, msg):
        position, problem = read_joint(msg.name, msg.position, self._joint_name, self._joint_reader)
        if problem:
            rospy.logwarn_throttle(WARN_PERIOD, '%s: %s' % (rospy.get_name(), problem))
            return
        self.controller.readings.put('position', position, ros_time_s())

    # --- the control thread -----------------------------------------------------------------------
    def _send(self, output):
        self._command_pub.publish(Float64(output.command))
        if output.error is not None:
            self._error_pub.publish(Vector3(*output.error))
