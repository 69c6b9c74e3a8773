"""The control-server base: one preemptible ActionLib server skeleton for every controller of the package.

``ControlServer`` owns what all controllers share: taking goals (a new goal preempts the running one and
its first command goes out at once, in the goal callback), cancel, shutdown, a ROS time jump back (a
simulator restart), the ending of a goal (the safe command first, then the log line), the control thread
(``control_loop``) and the lock order. A server supplies only what differs, as methods:

``accept(goal)``
    Why the goal cannot be run (a sentence), or None; may keep what it needs of the goal.
``measure(now)``
    ``(measurement, None)``, or ``(None, why there is none fit to control with)``; ``now`` is a rospy.Time.
``begin(measurement)``
    The accepted goal starts from this measurement (reset the law, the settle check).
``step(now, measurement, dt)``
    One control step: compute and publish the command. Returns None to go on, or ``(how, reason)`` to end
    the goal (``how``: 'succeed', 'abort'); an exception ends the goal ABORTED "<failure_text>: ...".
``safe_stop()``
    Publish the command that leaves the actuator at rest.
``restart(now)``
    After a jump back to ``now``: the control state starts afresh (readings from before the jump are
    already dropped from ``self.readings``).
``describe(goal)``
    The goal as log lines show it.

Every goal ends in a terminal state with a reason text. Every end but a preemption by a new goal leaves the
actuator safe. Callbacks run under ``self.lock`` (actionlib's own, which it holds around the goal and
preempt callbacks, so the control thread taking it keeps one lock order); sensor callbacks only ``put``
into ``self.readings`` (a leaf lock).
"""
import threading

import rospy

from tutorial_controller.ros import rospy_internals
from tutorial_controller.ros.control_loop import run_control_loop
from tutorial_controller.ros.publishers import CONTROLLER_STALL_GUARD, make_synchronous
from tutorial_controller.ros.restartable_action_server import RestartableSimpleActionServer, time_jump_reason

WARN_PERIOD = 5.0   # s between repeated warnings about bad sensor messages (rospy's throttle: ROS time)

_VERBS = {'succeed': 'succeeded', 'abort': 'aborted', 'preempt': 'preempted'}


class ControlServer(object):
    """See the module docstring. ``readings``: a ``readings.Readings`` of the sensors ``measure`` uses."""

    failure_text = 'control law failed'

    def __init__(self, action_name, action_class, rate, readings):
        self.action_name = action_name
        self.readings = readings
        self._rate = rate
        spec = action_class()
        self._result_class = type(spec.action_result.result)
        self.feedback_class = type(spec.action_feedback.feedback)
        self._server = RestartableSimpleActionServer(action_name, action_class, auto_start=False)
        self._server.on_time_jump = self._time_jumped
        self._server.register_goal_callback(self._on_goal)
        self._server.register_preempt_callback(self._on_preempt)
        self.lock = rospy_internals.action_lock(self._server)
        self._wake = threading.Condition(self.lock)
        self.goal = None               # the active goal, None when idle
        self._last_step = None         # ROS time of the last control step
        self._shutting_down = False
        self._thread = threading.Thread(target=self._control_loop, name='%s_loop' % action_name)
        self._thread.daemon = True

    # --- what a server supplies -------------------------------------------------------------------
    def accept(self, goal):
        raise NotImplementedError

    def measure(self, now):
        raise NotImplementedError

    def begin(self, measurement):
        raise NotImplementedError

    def step(self, now, measurement, dt):
        raise NotImplementedError

    def safe_stop(self):
        raise NotImplementedError

    def restart(self, now):
        pass

    def describe(self, goal):
        return str(goal)

    def ready_text(self):
        return '%.0f Hz' % self._rate

    # --- life cycle -------------------------------------------------------------------------------
    def start(self):
        rospy.on_shutdown(self._on_shutdown)
        self._server.start()
        try:   # the feedback goes out every step too: write it in the control thread, guarded
            make_synchronous(rospy_internals.feedback_publisher(self._server), CONTROLLER_STALL_GUARD)
        except rospy_internals.InternalsMissing as error:
            rospy_internals.report_missing(error)
        self._thread.start()
        rospy.loginfo('%s: action %s ready (%s)', rospy.get_name(), self.action_name, self.ready_text())

    def _on_shutdown(self):
        with self.lock:
            self._shutting_down = True
            if self.goal is not None:
                self.finish('abort', 'server shutting down')
            self._wake.notify_all()

    def publish_feedback(self, feedback):
        self._server.publish_feedback(feedback)

    # --- goals (actionlib calls these with self.lock held) ----------------------------------------
    def _on_preempt(self):
        if self._server.is_new_goal_available():
            return   # _on_goal takes over without stopping the actuator in between
        if self.goal is not None:
            self.finish('preempt', 'canceled by a client')

    def _on_goal(self):
        replaced = None
        if self._server.is_active() and self.goal is not None:
            replaced = self.goal
            self.finish('preempt', 'preempted by a new goal', safe=False, log=False)
        goal = self._server.accept_new_goal()
        if goal is None:
            return
        self.goal = goal
        if self._server.is_preempt_requested():
            self.finish('preempt', 'canceled before it started')
            return
        if self._shutting_down:
            self.finish('abort', 'server shutting down')
            return
        problem = self.accept(goal)
        if problem:
            self.finish('abort', problem)
            return
        now = rospy.get_rostime()
        measurement, problem = self.measure(now)
        if problem:
            self.finish('abort', problem)
            return
        self.begin(measurement)
        self._last_step = now
        self._checked_step(now, measurement, 0.0)
        self._wake.notify_all()
        # logged after the new goal's first command: a log line takes milliseconds
        if replaced is not None:
            rospy.loginfo('%s: goal %s preempted by a new goal %s', rospy.get_name(), self.describe(replaced),
                          self.describe(goal))

    def finish(self, how, reason, safe=True, log=True):
        """Ends the active goal ('succeed', 'abort', 'preempt') with a reason; ``safe``: the safe command
        goes out first, then the log line (logging takes milliseconds)."""
        result = self._result_class()
        result.ok = how == 'succeed'
        if how == 'succeed':
            self._server.set_succeeded(result, reason)
        elif how == 'abort':
            self._server.set_aborted(result, reason)
        else:
            self._server.set_preempted(result, reason)
        goal, self.goal = self.goal, None
        if safe:
            self.safe_stop()
        if log:
            log_line = rospy.logerr if how == 'abort' else rospy.loginfo
            log_line('%s: goal %s %s: %s', rospy.get_name(), self.describe(goal), _VERBS[how], reason)

    # --- control ----------------------------------------------------------------------------------
    def _checked_step(self, now, measurement, dt):
        try:
            outcome = self.step(now, measurement, dt)
        except Exception as error:   # a broken law must end the goal, not the control thread
            self.finish('abort', '%s: %s' % (self.failure_text, error))
            return
        if outcome is not None and self.goal is not None:
            self.finish(*outcome)

    def _control_step(self):
        now = rospy.get_rostime()
        if now < self._last_step:
            self._time_jumped(now)
            return
        measurement, problem = self.measure(now)
        if problem:
            self.finish('abort', problem)
            return
        dt = (now - self._last_step).to_sec()
        self._last_step = now
        self._checked_step(now, measurement, dt)

    def _time_jumped(self, now):
        """ROS time moved backwards (a simulator restart): the world the goal was started in is gone.

        The active goal ends ABORTED and the actuator is left safe; readings from before the jump are
        dropped (neither a hold command nor a new goal's start); the control state starts afresh; the goals
        stamped before the jump are forgotten so that new ones are taken.
        """
        with self.lock:
            rospy.logwarn('%s: ROS time moved backwards to %.3f s', rospy.get_name(), now.to_sec())
            self.readings.drop_after(now.to_sec())
            if self.goal is not None:
                self.finish('abort', time_jump_reason(now))
            else:
                self.safe_stop()
            self.restart(now)
            self._server.forget_pre_jump_goals(now)
            self._last_step = now

    def _control_loop(self):
        run_control_loop(self.lock, self._wake, self._rate,
                         active=lambda: self.goal is not None, shutting_down=lambda: self._shutting_down,
                         step=self._control_step, time_jumped=self._time_jumped)
