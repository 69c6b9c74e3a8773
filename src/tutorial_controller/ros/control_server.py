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

The control thread (``control_loop``) is woken when ROS time reaches the next step of the goal's grid
(``control.timing.StepSchedule``), not on every /clock message, and at least every ``LIVENESS_POLL_S``
wall seconds while a goal runs: **liveness on the wall clock**. If ROS time or any sensor (the readings'
arrival, on the wall clock) makes no progress for ``~liveness_timeout`` wall seconds, the goal ends
ABORTED with that reason and the safe command goes out. A paused simulation is not a fault until then.

A **restart** is this node's own clock going back (``control_loop.StepClock``: more than
``BACKWARDS_TOLERANCE_NS``), never a goal's stamp; it is handled before the next goal is looked at.

**Goal floods**:
- a goal is taken (the running one preempted, the first step run) in the goal callback only if no goal
  was taken within the last control period; else the next step of the grid, within one period, takes
  the newest goal, and SimpleActionServer cancels those it replaced meanwhile;
- a step that is due when a goal comes runs before the goal is looked at (the goal threads would
  otherwise hold the lock nearly all the time);
- the control thread's wake-ups are the goal's steps only (``_plan``), so that /clock's receive thread
  wakes on the step grid (``control_loop``);
- log lines of goal ends are aggregated (at most one per ``LOG_PERIOD_S`` wall s per kind, with the count
  of the ones left out) and written by a thread of their own (``LineWriter``), not under the lock;
- actionlib's status messages are bounded (``restartable_action_server``).

Params every server reads (``CONTROL_PARAMS``, documented in each node): ``~rate`` within
[``RATE_MIN``, ``RATE_MAX``] Hz, ``~liveness_timeout`` (wall s) and ``~realtime_priority`` (0: normal
scheduling; 1-99: every thread of the server on ``SCHED_RR``, see ``realtime``; without the right to it
the server says so once and runs normally scheduled).
"""
import collections
import threading
import time

import rospy

from tutorial_controller.control.liveness import Liveness
from tutorial_controller.control.timing import StepSchedule
from tutorial_controller.params import Param, positive, within
from tutorial_controller.ros.realtime import priority_param
from tutorial_controller.ros import rospy_internals
from tutorial_controller.ros.control_loop import BACKWARDS_TOLERANCE_NS, StepClock, run_control_loop
from tutorial_controller.ros.node import use_realtime
from tutorial_controller.ros.publishers import CONTROLLER_STALL_GUARD, make_synchronous
from tutorial_controller.ros.restartable_action_server import RestartableSimpleActionServer, time_jump_reason

WARN_PERIOD = 5.0   # s between repeated warnings about bad sensor messages (rospy's throttle: ROS time)
RATE_MIN, RATE_MAX = 1.0, 1000.0   # Hz: below, one step a second is no control; above, rospy cannot keep up
LIVENESS_POLL_S = 0.1   # wall s between liveness checks while a goal runs and ROS time stands still
IDLE_POLL_S = 1.0       # wall s between looks at the clock without a goal (a jump back wakes it at once)
LOG_PERIOD_S = 1.0      # wall s: at most one log line per kind of goal end (a line costs milliseconds)
SHUTDOWN_LOG_S = 0.5    # wall s the shutdown waits for the goal-end lines still to be written

CONTROL_PARAMS = [
    Param('rate', 100.0, float, within(RATE_MIN, RATE_MAX), 'control rate, Hz (ROS time)'),
    Param('liveness_timeout', 2.0, float, positive, 'wall s without ROS time or sensor progress that abort a goal'),
    priority_param("the server's"),
]

_VERBS = {'succeed': 'succeeded', 'abort': 'aborted', 'preempt': 'preempted'}


class LogBudget(object):
    """At most one line per ``period`` wall s for each kind; the lines left out are counted into the next."""

    def __init__(self, period=LOG_PERIOD_S, wall=time.monotonic):
        self.period, self._wall = period, wall
        self._last, self._left_out = {}, {}

    def take(self, kind):
        """(True, lines left out since the last one) when a line may go out now, else (False, None)."""
        now = self._wall()
        if now - self._last.get(kind, -self.period) >= self.period:
            self._last[kind] = now
            return True, self._left_out.pop(kind, 0)
        self._left_out[kind] = self._left_out.get(kind, 0) + 1
        return False, None


class LineWriter(object):
    """Log lines written in order by a thread of their own, started by ``start()``: a log line takes
    milliseconds (rosout's serialization, the log file, stdout; 1.5-17 ms measured in a goal flood), and
    the goal-end lines are written under the action lock, which the control thread waits for. Lines
    beyond ``most`` waiting are dropped and counted (``dropped``). ``flush(timeout)``: waits (wall s) until
    every line is written; True if they were."""

    def __init__(self, name, most=1000):
        self._name, self._most = name, most
        self._cond = threading.Condition()
        self._lines = collections.deque()
        self._writing = False
        self.dropped = 0

    def start(self):
        thread = threading.Thread(target=self._run, name=self._name)
        thread.daemon = True
        thread.start()

    def write(self, log_line, *args):
        with self._cond:
            if len(self._lines) >= self._most:
                self.dropped += 1
                return
            self._lines.append((log_line, args))
            self._cond.notify_all()

    def _run(self):
        while True:
            with self._cond:
                while not self._lines:
                    self._cond.wait()
                log_line, args = self._lines.popleft()
                self._writing = True
            try:
                log_line(*args)
            finally:
                with self._cond:
                    self._writing = False
                    self._cond.notify_all()

    def flush(self, timeout):
        deadline = time.monotonic() + timeout
        with self._cond:
            while self._lines or self._writing:
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._cond.wait(left)
        return True


class ControlServer(object):
    """See the module docstring. ``readings``: a ``readings.Readings`` of the sensors ``measure`` uses."""

    failure_text = 'control law failed'

    def __init__(self, action_name, action_class, rate, readings, liveness_timeout=CONTROL_PARAMS[1].default,
                 realtime_priority=0):
        self.action_name = action_name
        self.readings = readings
        self._rate = rate
        self._period_ns = int(round(1e9 / rate))
        self._schedule = StepSchedule(self._period_ns)
        self._liveness_timeout = liveness_timeout
        self._realtime_priority = realtime_priority
        self._liveness = Liveness(liveness_timeout)
        self._liveness_poll = min(LIVENESS_POLL_S, liveness_timeout / 4.0)
        self._log_budget = LogBudget()
        self._lines = LineWriter('%s_log' % action_name)
        spec = action_class()
        self._result_class = type(spec.action_result.result)
        self.feedback_class = type(spec.action_feedback.feedback)
        self._server = RestartableSimpleActionServer(action_name, action_class, auto_start=False)
        self._server.before_goal = self._before_goal
        self._server.register_goal_callback(self._on_goal)
        self._server.register_preempt_callback(self._on_preempt)
        self.lock = rospy_internals.action_lock(self._server)
        self._clock = StepClock(self._period_ns)
        readings.pace_from(self._clock.pace)
        self.goal = None               # the active goal, None when idle
        self._last_step = None         # ROS time of the last control step
        self._first_step_ns = None     # ROS time (ns) of the last first step run in a goal callback
        self._status_due_ns = None     # ROS time (ns) of the next action status message
        self._goal_pending = False     # a goal that came in a flood waits for the next step of the grid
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
        # the feedback goes out every step: written in the control thread, guarded; a queued result
        # publisher (50) drops results under a goal flood, and every goal's end must be heard
        for kind in ('feedback', 'result'):
            try:
                make_synchronous(rospy_internals.action_publisher(self._server, kind), CONTROLLER_STALL_GUARD)
            except rospy_internals.InternalsMissing as error:
                rospy_internals.report_missing(error)
        if self._realtime_priority:   # every thread so far; the control thread, started next, inherits it
            use_realtime(self._realtime_priority)
        self._lines.start()
        self._thread.start()
        rospy.loginfo('%s: action %s ready (%s)', rospy.get_name(), self.action_name, self.ready_text())

    def _on_shutdown(self):
        with self.lock:
            self._shutting_down = True
            if self.goal is not None:
                self.finish('abort', 'server shutting down')
        self._clock.wake()
        self._lines.flush(SHUTDOWN_LOG_S)

    def watch(self, key, subscriber):
        """``subscriber`` delivers the readings of ``key``: while its reader thread holds an unread message
        (in the socket, or read but not yet handed over: ``rospy_internals.ReaderBehind``) the sensor is
        not silent. Its reader is only behind, and falling behind is not silence."""
        try:
            reader = rospy_internals.ReaderBehind(subscriber)
        except rospy_internals.InternalsMissing as error:
            rospy_internals.report_missing(error)
            return subscriber

        def waiting():
            try:
                return reader.behind()
            except rospy_internals.InternalsMissing as error:
                rospy_internals.report_missing(error)
                return False
        self.readings.watch(key, waiting)
        return subscriber

    def publish_feedback(self, feedback):
        self._server.publish_feedback(feedback)

    # --- goals (actionlib calls these with self.lock held) ----------------------------------------
    def _on_preempt(self):
        if self._server.is_new_goal_available():
            return   # _on_goal takes over without stopping the actuator in between
        if self.goal is not None:
            self.finish('preempt', 'canceled by a client')

    def _on_goal(self):
        now = rospy.get_rostime()
        if self.goal is not None and self._first_step_ns is not None and self._schedule.due_ns is not None \
                and 0 <= now.to_nsec() - self._first_step_ns < self._period_ns:
            # a flood: a goal started less than a period ago. The next step of the grid (within one
            # period) takes the newest goal; SimpleActionServer cancels the ones it replaces meanwhile.
            self._goal_pending = True
            return
        self._take_goal(now)

    def _take_pending(self, now):
        """Takes the goal that came in a flood, if one waits; True if it did."""
        if not self._goal_pending:
            return False
        self._goal_pending = False
        if not self._server.is_new_goal_available():
            return False
        self._take_goal(now)
        return True

    def _take_goal(self, now):
        self._goal_pending = False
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
        now_ns = now.to_nsec()
        if replaced is None:   # from idle: plain sensor ages, liveness from now
            self.readings.stop_stepping()
            self._liveness = Liveness(self._liveness_timeout)
            self._liveness.observe(time.monotonic(), now_ns)
        self._first_step_ns = now_ns
        self._start_goal(now)
        self._clock.wake()
        # logged after the new goal's first command: a log line takes milliseconds
        if replaced is not None:
            self._log('preempt', rospy.loginfo, 'goal %s preempted by a new goal %s' % (
                self.describe(replaced), self.describe(goal)))

    def _start_goal(self, now):
        """The goal's first step, at ``now``; the grid of its steps starts there."""
        self.readings.stepping(now.to_sec(), 2e-9 * self._period_ns)
        measurement, problem = self.measure(now)
        if problem:
            self.finish('abort', problem)
            return
        self.begin(measurement)
        self._last_step = now
        self._checked_step(now, measurement, 0.0)
        if self.goal is not None:
            self._schedule.start(now.to_nsec())

    def _log(self, kind, log_line, text):
        go, left_out = self._log_budget.take(kind)
        if go:
            more = ' (and %d more like it in the last %g s)' % (left_out, LOG_PERIOD_S) if left_out else ''
            self._lines.write(log_line, '%s: %s%s', rospy.get_name(), text, more)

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
            self._log(how, rospy.logerr if how == 'abort' else rospy.loginfo,
                      'goal %s %s: %s' % (self.describe(goal), _VERBS[how], reason))

    # --- control ----------------------------------------------------------------------------------
    def _checked_step(self, now, measurement, dt):
        try:
            outcome = self.step(now, measurement, dt)
        except Exception as error:   # a broken law must end the goal, not the control thread
            self.finish('abort', '%s: %s' % (self.failure_text, error))
            return
        if outcome is not None and self.goal is not None:
            self.finish(*outcome)

    def _control_step(self, now):
        if self._last_step is not None and now.to_nsec() < self._last_step.to_nsec() - BACKWARDS_TOLERANCE_NS:
            self._time_jumped(now)
            return
        if self._take_pending(now):
            return
        self.readings.stepping(now.to_sec(), 2e-9 * self._period_ns)
        measurement, problem = self.measure(now)
        if problem:
            self.finish('abort', problem)
            return
        dt = (now - self._last_step).to_sec()
        self._last_step = now
        self._checked_step(now, measurement, dt)
        if self.goal is not None:
            self._schedule.advance(now.to_nsec())

    def _before_goal(self):
        """Under the lock, before actionlib looks at a goal: a pending jump back is handled first, and a
        step that is due runs here: under a goal flood the goal threads hold the lock nearly all the
        time, and the control thread (Python's locks are not fair) would wait behind them."""
        self._take_jump()
        if self.goal is not None and self._schedule.is_due(rospy.get_rostime().to_nsec()):
            self._tick()

    def _take_jump(self):
        """A jump back that the clock has seen and nobody handled yet is handled now (before a goal)."""
        jump = self._clock.take_jump()
        if jump is not None:
            self._time_jumped(rospy.get_rostime())

    def _time_jumped(self, now):
        """ROS time moved backwards (a simulator restart): the world the goal was started in is gone.

        The active goal ends ABORTED and the actuator is left safe; readings from before the jump are
        dropped (neither a hold command nor a new goal's start); the control state starts afresh; the goals
        stamped before the jump are forgotten so that new ones are taken.
        """
        with self.lock:
            self._clock.take_jump()   # this one
            rospy.logwarn('%s: ROS time moved backwards to %.3f s', rospy.get_name(), now.to_sec())
            self.readings.drop_after(now.to_sec())
            if self.goal is not None:
                self.finish('abort', time_jump_reason(now))
            else:
                self.safe_stop()
            if self._goal_pending and self._server.is_new_goal_available():   # from the old world too
                self.goal = self._server.accept_new_goal()
                if self.goal is not None:
                    self.finish('abort', time_jump_reason(now))
            self._goal_pending = False
            self.restart(now)
            self._server.forget_pre_jump_goals(now)
            self._last_step = now
            self._first_step_ns = None
            self._schedule.stop()
            self._status_due_ns = None

    # --- the control thread -----------------------------------------------------------------------
    def _plan(self):
        """(next wake-up's ROS time in ns or None, wall timeout, stop): read under the lock. While a goal
        runs the wake-ups are its steps (``StepSchedule.wake_up_ns``)."""
        if self._shutting_down:
            return None, None, True
        if self.goal is None:
            return self._status_due_ns, 0.0 if self._goal_pending else IDLE_POLL_S, False
        return self._schedule.wake_up_ns(self._status_due_ns), self._liveness_poll, False

    def _status_heartbeat(self, now_ns):
        """The action status every status period of ROS time (actionlib's timer thread is stopped)."""
        period = self._server.status_period
        if period is None:
            return
        due = self._status_due_ns
        if due is None or now_ns >= due or now_ns < due - 2e9 * period:
            self._server.publish_status_heartbeat()
            self._status_due_ns = now_ns + int(period * 1e9)

    def _tick(self):
        if self._shutting_down:
            return
        self._take_jump()
        self._server.flush_status()
        now = rospy.get_rostime()
        now_ns = now.to_nsec()
        self._status_heartbeat(now_ns)
        if self.goal is None:
            self._take_pending(now)   # the goal it was to replace ended first
            return
        wall = time.monotonic()
        self._liveness.observe(wall, now_ns)
        problem = self._liveness.problem(wall, self.readings.arrivals())
        if problem:
            self.finish('abort', problem)
            return
        if self._schedule.is_due(now_ns):
            self._control_step(now)

    def _control_loop(self):
        run_control_loop(self.lock, self._clock, self._plan, self._tick)
