"""Generic preemptible ActionLib servo server: any control law, any action with a ``position`` goal.

The chapter's ControllerServer, minus its control law: ``pid_server`` plugs in the PID law, the fuzzy
server its fuzzy law. The law is any object with ``reset(measurement)`` and
``update(setpoint, measurement, dt) -> command`` (see ``pid.py``); the server calls it under
``server.lock``, which a law's owner also takes to change it at run time (dynamic_reconfigure).

Usage (in a node)::

    settings = read_private(SERVO_PARAMS + MY_LAW_PARAMS)
    server = ServoActionServer('pid_control', TutorialAction, law, settings)
    server.start()
    rospy.spin()

Goal switch within one control period: the stock ``SimpleActionServer`` execute-callback pattern waits up
to 0.1 s after a callback returns before it takes the next goal. This server, on the package's
control-server base (``ros.control_server``), takes goals in the goal callback instead: the replaced one
ends PREEMPTED and the first command for the new setpoint is published right there; a control thread on
ROS time runs the following steps. Every goal ends in a terminal state with a reason text, and every end leaves the servo
safe (``~command_mode`` velocity: 0; position: hold the measured angle). A ROS time jump back (simulator
restart) ends the active goal (ABORTED) and the server takes new goals on the new clock.

:ROS Parameters:
    ``~rate`` (float, 100.0): control rate, Hz (ROS time), within [1, 1000].
    ``~liveness_timeout`` (float, 2.0): wall s; a goal is ABORTED when ROS time or the encoder makes
    no progress for that long (a dead simulator stops /clock: ROS time timeouts never fire).
    ``~realtime_priority`` (int, 0): 1-99 puts every thread of the server on SCHED_RR at that priority
    (ahead of every normally scheduled process: a goal flood on a busy machine no longer delays the
    loop by the kernel's run queue); needs CAP_SYS_NICE or an rtprio limit, else one warning and normal
    scheduling; 0: normal scheduling.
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
import math

import rospy
from geometry_msgs.msg import Vector3
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from tutorial_controller.joint_state import JointStateReader, read_joint
from tutorial_controller.params import Param, non_negative, one_of, ordered_pair, positive
from tutorial_controller.control.readings import Readings, Sensor
from tutorial_controller.ros.control_server import CONTROL_PARAMS, WARN_PERIOD, ControlServer
from tutorial_controller.ros.publishers import CONTROLLER_STALL_GUARD, sync_publisher
from tutorial_controller.servo.logic import COMMAND_MODES, goal_problem, safe_command
from tutorial_controller.control.settle import SettleCheck

ENCODER_TOPIC = '/sensor/encoder/servo'
SERVO_PARAMS = CONTROL_PARAMS + [
    Param('joint_name', 'servo_joint', str, lambda v: None if v else 'must not be empty'),
    Param('command_mode', 'velocity', str, one_of(*COMMAND_MODES)),
    Param('position_limits', [-math.pi, math.pi], list, ordered_pair),
    Param('sensor_timeout', 0.5, float, positive, 's of encoder silence that aborts a goal'),
    Param('goal_tolerance', 0.0, float, non_negative, 'rad; 0 = run until preempted'),
    Param('settle_time', 0.5, float, non_negative, 's within goal_tolerance to succeed'),
]


class ServoActionServer(ControlServer):
    """Runs ``law`` on the servo for each goal of ``action_name`` (see the module docstring)."""

    def __init__(self, action_name, action_class, law, settings):
        joint = settings['joint_name']
        ControlServer.__init__(self, action_name, action_class, settings['rate'], Readings(
            [Sensor('position', 'reading of %s on %s' % (joint, ENCODER_TOPIC), 'encoder')]),
            settings['liveness_timeout'], settings['realtime_priority'])
        self.law = law
        self._settings = settings
        self._limits = tuple(float(v) for v in settings['position_limits'])
        self._settle = SettleCheck(settings['goal_tolerance'], settings['settle_time'])
        self._joint_reader = JointStateReader([joint])
        # Synchronous publishers (see ros.publishers.sync_publisher): a queued rospy publisher hands each
        # message to a writer thread, which costs a GIL hand-over per message, CPU and delay. A stalled
        # subscriber cannot block the control step (run under the action lock): its writes time out.
        self._command_pub = sync_publisher('/motor/servo', Float64, CONTROLLER_STALL_GUARD)
        self._error_pub = sync_publisher('/control/error', Vector3, CONTROLLER_STALL_GUARD)
        self._sensor_sub = self.watch('position', rospy.Subscriber(ENCODER_TOPIC, JointState, self._on_joint_state,
                                                                   queue_size=1, tcp_nodelay=True))

    def ready_text(self):
        return '%.0f Hz, %s commands' % (self._settings['rate'], self._settings['command_mode'])

    def describe(self, goal):
        return '%.6g' % goal.position

    # --- encoder (its own thread; only the readings' leaf lock) -----------------------------------
    def _on_joint_state(self, msg):
        position, problem = read_joint(msg.name, msg.position, self._settings['joint_name'], self._joint_reader)
        if problem:
            rospy.logwarn_throttle(WARN_PERIOD, '%s: %s' % (rospy.get_name(), problem))
            return
        self.readings.put('position', position, rospy.get_rostime().to_sec())

    # --- the control-server hooks -----------------------------------------------------------------
    def accept(self, goal):
        return goal_problem(goal.position, self._limits)

    def measure(self, now):
        values, problem = self.readings.fresh(now.to_sec(), self._settings['sensor_timeout'],
                                              clock=lambda: rospy.get_rostime().to_sec())
        return (None, problem) if problem else (values[0], None)

    def begin(self, position):
        self.law.reset(position)
        self._settle.reset()

    def step(self, now, position, dt):
        setpoint = self.goal.position
        command = self.law.update(setpoint, position, dt)
        if not math.isfinite(command):
            return 'abort', 'control law returned %r for setpoint %.6g, position %.6g' % (command, setpoint, position)
        self._command_pub.publish(Float64(command))
        error = setpoint - position
        self._error_pub.publish(Vector3(setpoint, position, error))
        feedback = self.feedback_class()
        feedback.position = position
        self.publish_feedback(feedback)
        if self._settle.settled(error, now.to_sec()):
            return 'succeed', 'error within %.4f rad for %.3f s' % (
                self._settings['goal_tolerance'], self._settings['settle_time'])
        return None

    def restart(self, now):
        """A new world (simulator restart): the law forgets the old one's state (the PID its integral)."""
        restart = getattr(self.law, 'restart', None)
        if restart is not None:
            restart()

    def safe_stop(self):
        command = safe_command(self._settings['command_mode'], self.readings.latest('position'))
        if command is not None:
            self._command_pub.publish(Float64(command))
