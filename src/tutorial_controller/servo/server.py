"""Generic preemptible ActionLib servo server: any control law, any action with a ``position`` goal.

The chapter's ControllerServer, minus its control law: ``pid_server`` plugs in the PID law, the fuzzy
server its fuzzy law. The law is any object with ``reset(measurement)`` and
``update(setpoint, measurement, dt) -> command`` (see ``pid.py``); the server calls it under
``server.lock``, which a law's owner also takes to change it at run time (dynamic_reconfigure).

Usage (in a node)::

    settings = params.read_private(servo_server.SERVO_PARAMS + MY_LAW_PARAMS)
    server = ServoActionServer('pid_control', TutorialAction, law, settings)
    server.start()
    rospy.spin()

Goal switch within one control period: the stock ``SimpleActionServer`` execute-callback pattern waits up
to 0.1 s after a callback returns before it takes the next goal. This server uses the goal-callback mode
instead: the new goal is accepted in the goal callback, the replaced one ends PREEMPTED, and the first
command for the new setpoint is published right there; a control thread on ``rospy.Rate`` runs the
following steps. Every goal ends in a terminal state with a reason text, and every end leaves the servo
safe (``~command_mode`` velocity: 0; position: hold the measured angle). A ROS time jump back (simulator
restart) ends the active goal (ABORTED) and the server takes new goals on the new clock.

:ROS Parameters:
    ``~rate`` (float, 100.0): control rate, Hz (ROS time).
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
import threading

import rospy
from geometry_msgs.msg import Vector3
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from tutorial_controller.params import Param, non_negative, one_of, ordered_pair, positive
from tutorial_controller.ros.control_loop import run_control_loop
from tutorial_controller.ros.publishers import CONTROLLER_STALL_GUARD, make_synchronous, sync_publisher
from tutorial_controller.ros.restartable_action_server import RestartableSimpleActionServer, time_jump_reason
from tutorial_controller.servo.logic import COMMAND_MODES, SettleCheck, goal_problem, read_joint, safe_command

SERVO_PARAMS = [
    Param('rate', 100.0, float, positive, 'control rate (Hz)'),
    Param('joint_name', 'servo_joint', str, lambda v: None if v else 'must not be empty'),
    Param('command_mode', 'velocity', str, one_of(*COMMAND_MODES)),
    Param('position_limits', [-math.pi, math.pi], list, ordered_pair),
    Param('sensor_timeout', 0.5, float, positive, 's of encoder silence that aborts a goal'),
    Param('goal_tolerance', 0.0, float, non_negative, 'rad; 0 = run until preempted'),
    Param('settle_time', 0.5, float, non_negative, 's within goal_tolerance to succeed'),
]

WARN_PERIOD = 5.0   # s between repeated warnings about bad encoder messages


class ServoActionServer(object):
    """Runs ``law`` on the servo for each goal of ``action_name`` (see the module docstring)."""

    def __init__(self, action_name, action_class, law, settings):
        self.law = law
        self.action_name = action_name
        self._settings = settings
        self._limits = tuple(float(v) for v in settings['position_limits'])
        spec = action_class()
        self._result_class = type(spec.action_result.result)
        self._feedback_class = type(spec.action_feedback.feedback)

        self._server = RestartableSimpleActionServer(action_name, action_class, auto_start=False)
        self._server.on_time_jump = self._time_jumped
        self._server.register_goal_callback(self._on_goal)
        self._server.register_preempt_callback(self._on_preempt)
        # The action server's lock: actionlib holds it around the goal/preempt callbacks, so the control
        # thread taking the same (reentrant) lock keeps one lock order and cannot deadlock with them.
        self.lock = self._server.action_server.lock
        self._wake = threading.Condition(self.lock)
        self._setpoint = None          # of the active goal, None when idle
        self._last_step = None         # ROS time of the last control step
        self._settle = SettleCheck(settings['goal_tolerance'], settings['settle_time'])
        self._shutting_down = False

        self._sensor_lock = threading.Lock()   # leaf lock: nothing else is taken while it is held
        self._position = None
        self._heard_at = None          # ROS time of the last valid encoder reading

        # Synchronous publishers (see fast_ros.sync_publisher): a queued rospy publisher hands each
        # message to a writer thread, which costs a GIL hand-over per message, CPU and delay. A stalled
        # subscriber cannot block the control step (run under the action lock): its writes time out.
        self._command_pub = sync_publisher('/motor/servo', Float64, CONTROLLER_STALL_GUARD)
        self._error_pub = sync_publisher('/control/error', Vector3, CONTROLLER_STALL_GUARD)
        self._sensor_sub = rospy.Subscriber('/sensor/encoder/servo', JointState, self._on_joint_state,
                                            queue_size=1, tcp_nodelay=True)
        self._thread = threading.Thread(target=self._control_loop, name='control_loop')
        self._thread.daemon = True

    # --- life cycle -------------------------------------------------------------------------------
    def start(self):
        rospy.on_shutdown(self._on_shutdown)
        self._server.start()
        # the feedback goes out every step too
        make_synchronous(self._server.action_server.feedback_pub, CONTROLLER_STALL_GUARD)
        self._thread.start()
        rospy.loginfo('%s: action %s ready (%.0f Hz, %s commands)', rospy.get_name(), self.action_name,
                      self._settings['rate'], self._settings['command_mode'])

    def _on_shutdown(self):
        with self.lock:
            self._shutting_down = True
            if self._setpoint is not None:
                self._finish('abort', 'server shutting down')
            self._wake.notify_all()

    # --- encoder ----------------------------------------------------------------------------------
    def _on_joint_state(self, msg):
        position, problem = read_joint(msg.name, msg.position, self._settings['joint_name'])
        if problem:
            rospy.logwarn_throttle(WARN_PERIOD, '%s: %s' % (rospy.get_name(), problem))
            return
        with self._sensor_lock:
            self._position, self._heard_at = position, rospy.get_rostime()

    def _reading(self, now):
        """(position, problem): the latest reading, or why there is none fit to control with."""
        with self._sensor_lock:
            position, heard_at = self._position, self._heard_at
        joint = self._settings['joint_name']
        if heard_at is None:
            return None, 'no reading of %s on /sensor/encoder/servo yet' % joint
        age = (now - heard_at).to_sec()
        if age < 0 and heard_at <= rospy.get_rostime():
            age = 0.0   # the reading came in after ``now`` was taken
        if age < 0:
            return None, 'no reading of %s since ROS time jumped back' % joint
        if age > self._settings['sensor_timeout']:
            return None, 'encoder silent for %.3f s (~sensor_timeout %.3f s)' % (
                age, self._settings['sensor_timeout'])
        return position, None

    # --- goals (called by actionlib with self.lock held) ------------------------------------------
    def _on_preempt(self):
        if self._server.is_new_goal_available():
            return   # _on_goal takes over without stopping the servo in between
        if self._setpoint is not None:
            self._finish('preempt', 'canceled by a client')

    def _on_goal(self):
        replaced = None
        if self._server.is_active():
            replaced = self._setpoint
            self._finish('preempt', 'preempted by a new goal', safe=False, log=False)
        goal = self._server.accept_new_goal()
        if goal is None:
            return
        if self._server.is_preempt_requested():
            self._setpoint = goal.position
            self._finish('preempt', 'canceled before it started')
            return
        now = rospy.get_rostime()
        problem = goal_problem(goal.position, self._limits)
        position, sensor_problem = self._reading(now)
        problem = problem or sensor_problem
        self._setpoint = goal.position
        if problem or self._shutting_down:
            self._finish('abort', problem or 'server shutting down')
            return
        self.law.reset(position)
        self._settle.reset()
        self._last_step = now
        self._step(now, position, 0.0)
        self._wake.notify_all()
        if replaced is not None:   # logged after the new goal's first command: logging takes milliseconds
            rospy.loginfo('%s: goal %.4f preempted by a new goal %.4f', rospy.get_name(), replaced, goal.position)

    def _finish(self, how, reason, safe=True, log=True):
        """Ends the active goal ('succeed', 'abort', 'preempt') with a reason and leaves the servo safe."""
        result = self._result_class()
        result.ok = how == 'succeed'
        if how == 'succeed':
            self._server.set_succeeded(result, reason)
        elif how == 'abort':
            self._server.set_aborted(result, reason)
        else:
            self._server.set_preempted(result, reason)
        setpoint, self._setpoint = self._setpoint, None
        if safe:
            with self._sensor_lock:
                position = self._position
            command = safe_command(self._settings['command_mode'], position)
            if command is not None:
                self._command_pub.publish(Float64(command))
        if log:   # after the safe command: logging takes milliseconds
            log_line = rospy.logerr if how == 'abort' else rospy.loginfo
            log_line('%s: goal %.4f %s: %s', rospy.get_name(), setpoint,
                     {'succeed': 'succeeded', 'abort': 'aborted', 'preempt': 'preempted'}[how], reason)

    # --- control ----------------------------------------------------------------------------------
    def _step(self, now, position, dt):
        setpoint = self._setpoint
        try:
            command = self.law.update(setpoint, position, dt)
        except Exception as error:   # a broken law must end the goal, not the control thread
            self._finish('abort', 'control law failed: %s' % error)
            return
        if not math.isfinite(command):
            self._finish('abort', 'control law returned %r for setpoint %.4f, position %.4f' % (
                command, setpoint, position))
            return
        self._command_pub.publish(Float64(command))
        error = setpoint - position
        self._error_pub.publish(Vector3(setpoint, position, error))
        feedback = self._feedback_class()
        feedback.position = position
        self._server.publish_feedback(feedback)
        if self._settle.settled(error, now.to_sec()):
            self._finish('succeed', 'error within %.4f rad for %.3f s' % (
                self._settings['goal_tolerance'], self._settings['settle_time']))

    def _control_step(self):
        now = rospy.get_rostime()
        if now < self._last_step:
            self._time_jumped(now)
            return
        position, problem = self._reading(now)
        if problem:
            self._finish('abort', problem)
            return
        dt = (now - self._last_step).to_sec()
        self._last_step = now
        self._step(now, position, dt)

    def _time_jumped(self, now):
        """ROS time moved backwards (a simulator restart): the world the goal was started in is gone.

        The active goal ends ABORTED and the servo is left safe; the goals stamped before the jump are
        forgotten so that SimpleActionServer takes the new ones; the encoder gets a fresh timeout window.
        """
        with self.lock:
            rospy.logwarn('%s: ROS time moved backwards to %.3f s', rospy.get_name(), now.to_sec())
            with self._sensor_lock:
                if self._heard_at is not None and self._heard_at > now:
                    # the reading is the old simulation's: neither a hold command nor a new goal's start
                    self._position = self._heard_at = None
            if self._setpoint is not None:
                self._finish('abort', time_jump_reason(now))
            self._server.forget_pre_jump_goals(now)
            self._last_step = now

    def _control_loop(self):
        run_control_loop(self.lock, self._wake, self._settings['rate'],
                         active=lambda: self._setpoint is not None, shutting_down=lambda: self._shutting_down,
                         step=self._control_step, time_jumped=self._time_jumped)
