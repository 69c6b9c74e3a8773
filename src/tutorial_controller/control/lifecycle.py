"""The goal lifecycle of a preemptible control server, pure: events in, actions out.

One state machine for every controller and every middleware. A middleware adapter (``ros1.control_server`` for
rospy's actionlib) turns its callbacks into the events below and carries out the actions it gets back, in
order. Every event is handled in one context, the adapter's control thread; nothing here blocks, reads a
clock or knows a message type. Times are integer nanoseconds of ROS time and float seconds of wall time.

Events (each method returns the list of actions to carry out):

``goal_received(goal_id, handle, goal, stamp_ns, now_ns)``
    A client sent ``goal`` (the controller's own goal value); ``handle`` is the adapter's, passed back.
``cancel_requested(goal_id)``
    A client asked to cancel that goal.
``tick(now_ns, wall)``
    The control thread woke: a waiting goal may be taken, liveness is checked, a step may be due.
``clock_jumped(now_ns)``
    ROS time went back to ``now_ns`` (a simulator restart): the one detector is the adapter's clock.
``shutdown()``
    The node is stopping.

Actions: ``Command(payload)`` send a command (the controller's own value, the safe one included);
``Accept(handle)`` the goal becomes the active one; ``Feedback(handle, payload)``; ``End(handle, outcome,
reason)`` the goal's terminal state; ``Log(kind, error, text)`` a log line (``kind`` names its budget).

The rules:

- One goal is active. A newer goal takes over: the active one ends PREEMPTED "preempted by a new goal" and
  the new goal's first command goes out in the same control period, with no safe command in between.
- Goals are ordered by their stamps, as actionlib's SimpleActionServer orders them: a goal stamped before
  the goal held (active or waiting) is PREEMPTED on arrival, and a waiting goal that a newer one replaces is
  PREEMPTED too ("canceled because another goal was received").
- A goal canceled while it waits ends CANCELED "canceled before it started"; the active goal runs on.
- Every other end leaves the actuator safe: the safe command first, then the terminal state, then the log
  line (a log line takes milliseconds).
- Goal floods: a goal within one control period of the last one taken waits for the next step of the grid
  (within one period), and the newest waiting goal is the one taken.
- Steps run on a fixed grid of ROS time (``timing.StepGrid``); a step the thread was too late for is
  skipped, not run back to back.
- Liveness on the wall clock: while a goal runs, ROS time and every sensor must make progress at least once
  every ``liveness_timeout`` wall seconds, else the goal ends ABORTED with what stood still. A killed
  simulator stops /clock, so no ROS-time timeout could fire.
- A jump back of ROS time ends the active (and a waiting) goal ABORTED, drops the readings from after the
  jump's target (they are the old world's), forgets the old goals' stamps, and the next goal starts a new
  world (``Controller.starting(..., restarted=True)``: the PID's integral starts from zero).
- A controller hook that raises ends the goal ABORTED "<failure_text>: <error>"; the server goes on.
- At shutdown the active goal and every later one end ABORTED "server shutting down".
"""
import collections
import enum

from tutorial_controller.control.liveness import Liveness
from tutorial_controller.control.timing import StepGrid


class Outcome(enum.Enum):
    SUCCEEDED = 'succeeded'
    ABORTED = 'aborted'
    PREEMPTED = 'preempted'   # a newer goal took over (or replaced it before it started)
    CANCELED = 'canceled'     # a client canceled it (running, or before it started)


Command = collections.namedtuple('Command', 'payload')
Accept = collections.namedtuple('Accept', 'handle')
Feedback = collections.namedtuple('Feedback', 'handle payload')
End = collections.namedtuple('End', 'handle outcome reason')
Log = collections.namedtuple('Log', 'kind error text')


class Step(collections.namedtuple('Step', 'command feedback outcome reason')):
    """What a controller's ``update`` returns: the command to send (None: none), the feedback to publish
    (None: none this step) and, to end the goal, its outcome and reason."""

    def __new__(cls, command, feedback=None, outcome=None, reason=None):
        return super(Step, cls).__new__(cls, command, feedback, outcome, reason)


def describe(goal):
    """A goal as log lines show it: numbers to 6 significant digits."""
    if isinstance(goal, (tuple, list)):
        return '(%s)' % ', '.join(describe(value) for value in goal)
    if isinstance(goal, float):
        return '%.6g' % goal
    return str(goal)


def time_jump_reason(now_ns):
    return 'ROS time jumped back to %.3f s (simulator restart?): goal ended' % (now_ns / 1e9)


class _Goal(object):
    __slots__ = ('goal_id', 'handle', 'goal', 'stamp_ns', 'canceled')

    def __init__(self, goal_id, handle, goal, stamp_ns):
        self.goal_id, self.handle, self.goal, self.stamp_ns = goal_id, handle, goal, stamp_ns


class GoalLifecycle(object):
    """See the module docstring. ``controller``: a ``control.controller.Controller``; ``readings``: the
    ``control.readings.Readings`` its sensors fill (the lifecycle times their steps, drops them at a jump and
    judges their liveness); ``describe(goal)``: the goal as log lines show it."""

    def __init__(self, controller, readings, period_ns, liveness_timeout, describe=describe):
        self.controller = controller
        self._readings = readings
        self._describe = describe
        self.period_ns = int(period_ns)
        self._schedule = StepGrid(self.period_ns)
        self._liveness_timeout = liveness_timeout
        self._liveness = Liveness(liveness_timeout)
        self.active = None        # the _Goal running
        self._waiting = None      # the newest _Goal not taken yet
        self._held_stamp_ns = None   # stamp of the newest goal held (stamp order)
        self._taken_ns = None     # ROS time the last goal was taken (flood rule)
        self._last_step_ns = None
        self._restarted = False   # a jump back since the last goal started
        self.shutting_down = False

    # --- events --------------------------------------------------------------------------------------
    def goal_received(self, goal_id, handle, goal, stamp_ns, now_ns):
        new = _Goal(goal_id, handle, goal, stamp_ns)
        if self.shutting_down:
            return self._abort_unstarted(new, 'server shutting down')
        if self._held_stamp_ns is not None and stamp_ns < self._held_stamp_ns:
            return [End(handle, Outcome.PREEMPTED, 'canceled because another goal was received')]
        actions = []
        if self._waiting is not None:
            actions.append(End(self._waiting.handle, Outcome.PREEMPTED, 'canceled because another goal was received'))
        self._waiting, self._held_stamp_ns = new, stamp_ns
        if self._may_take(now_ns):
            actions += self._take(now_ns)
        return actions

    def cancel_requested(self, goal_id):
        if self._waiting is not None and self._waiting.goal_id == goal_id:
            waiting, self._waiting = self._waiting, None
            return [End(waiting.handle, Outcome.CANCELED, 'canceled before it started')]
        if self.active is not None and self.active.goal_id == goal_id:
            return self._end(Outcome.CANCELED, 'canceled by a client')
        return []

    def tick(self, now_ns, wall):
        if self.shutting_down:
            return []
        if self._waiting is not None and (self.active is None or self._schedule.is_due(now_ns)):
            return self._take(now_ns)
        if self.active is None:
            return []
        self._liveness.observe(wall, now_ns)
        problem = self._liveness.problem(wall, self._readings.arrivals())
        if problem:
            return self._end(Outcome.ABORTED, problem)
        if not self._schedule.is_due(now_ns):
            return []
        actions = self._step(now_ns)
        if self.active is not None:
            self._schedule.advance(now_ns)
        return actions

    def clock_jumped(self, now_ns):
        self._readings.drop_after(now_ns / 1e9)
        reason = time_jump_reason(now_ns)
        if self.active is not None:
            actions = self._end(Outcome.ABORTED, reason)
        else:
            actions = self._safe()
        if self._waiting is not None:
            waiting, self._waiting = self._waiting, None
            actions += self._abort_unstarted(waiting, reason)
        self._held_stamp_ns = self._taken_ns = self._last_step_ns = None
        self._schedule.stop()
        self._restarted = True
        return actions

    def shutdown(self):
        self.shutting_down = True
        actions = self._end(Outcome.ABORTED, 'server shutting down') if self.active is not None else []
        if self._waiting is not None:
            waiting, self._waiting = self._waiting, None
            actions += self._abort_unstarted(waiting, 'server shutting down')
        return actions

    # --- when to wake ----------------------------------------------------------------------------------
    def wake_up_ns(self, status_due_ns=None):
        """When the control thread is to wake next (ROS ns, or None): at the next step of the active goal (a
        waiting goal is taken there), else at ``status_due_ns`` (``timing.StepGrid.wake_up_ns``)."""
        return self._schedule.wake_up_ns(status_due_ns)

    def waiting_for_step(self):
        """A goal waits for the next step of the grid (the flood rule)."""
        return self._waiting is not None

    # --- the rules -------------------------------------------------------------------------------------
    def _may_take(self, now_ns):
        """Not within one period of the last goal taken, while it runs (the flood rule)."""
        return self.active is None or self._taken_ns is None or not 0 <= now_ns - self._taken_ns < self.period_ns

    def _take(self, now_ns):
        new, self._waiting = self._waiting, None
        replaced, actions = self.active, []
        if replaced is not None:
            actions.append(End(replaced.handle, Outcome.PREEMPTED, 'preempted by a new goal'))
            self.active = None
        actions.append(Accept(new.handle))
        self.active = new
        problem = self._call(self.controller.validate, new.goal)
        if problem:
            return actions + self._end(Outcome.ABORTED, problem)
        readings = self._readings
        if replaced is None:   # from idle: plain sensor ages, liveness from now
            readings.stop_stepping()
            self._liveness = Liveness(self._liveness_timeout)
        self._taken_ns = now_ns
        readings.stepping(now_ns / 1e9, 2e-9 * self.period_ns)
        measurement, problem = self.controller.measure(now_ns / 1e9)
        if problem:
            return actions + self._end(Outcome.ABORTED, problem)
        try:
            self.controller.starting(new.goal, measurement, self._restarted)
        except Exception as error:   # a broken controller ends the goal, not the server
            return actions + self._end(Outcome.ABORTED, '%s: %s' % (self.controller.failure_text, error))
        self._restarted = False
        self._last_step_ns = now_ns
        actions += self._update(now_ns, measurement, 0.0)
        if self.active is not None:
            self._schedule.start(now_ns)
        if replaced is not None:   # after the new goal's first command
            actions.append(Log('preempt', False, 'goal %s preempted by a new goal %s' % (
                self._describe(replaced.goal), self._describe(new.goal))))
        return actions

    def _step(self, now_ns):
        self._readings.stepping(now_ns / 1e9, 2e-9 * self.period_ns)
        measurement, problem = self.controller.measure(now_ns / 1e9)
        if problem:
            return self._end(Outcome.ABORTED, problem)
        dt = (now_ns - self._last_step_ns) / 1e9
        self._last_step_ns = now_ns
        return self._update(now_ns, measurement, dt)

    def _update(self, now_ns, measurement, dt):
        active = self.active
        try:
            step = self.controller.update(active.goal, now_ns / 1e9, measurement, dt)
        except Exception as error:   # a broken law must end the goal, not the control thread
            return self._end(Outcome.ABORTED, '%s: %s' % (self.controller.failure_text, error))
        actions = []
        if step.command is not None:
            actions.append(Command(step.command))
        if step.feedback is not None:
            actions.append(Feedback(active.handle, step.feedback))
        if step.outcome is not None:
            actions += self._end(step.outcome, step.reason)
        return actions

    def _call(self, hook, *args):
        try:
            return hook(*args)
        except Exception as error:
            return '%s: %s' % (self.controller.failure_text, error)

    def _safe(self):
        try:
            command = self.controller.stopping()
        except Exception:   # nothing safer can be sent than what the controller cannot compute
            return []
        return [] if command is None else [Command(command)]

    def _end(self, outcome, reason):
        """Ends the active goal, leaving the actuator safe."""
        active, self.active = self.active, None
        self._schedule.stop()
        actions = self._safe()
        actions.append(End(active.handle, outcome, reason))
        actions.append(Log(outcome.value, outcome is Outcome.ABORTED, 'goal %s %s: %s' % (
            self._describe(active.goal), 'preempted' if outcome is Outcome.CANCELED else outcome.value, reason)))
        return actions

    def _abort_unstarted(self, goal, reason):
        """A goal that never ran ends ABORTED: accepted first (a terminal state other than canceled needs it)."""
        return [Accept(goal.handle), End(goal.handle, Outcome.ABORTED, reason),
                Log(Outcome.ABORTED.value, True, 'goal %s aborted: %s' % (self._describe(goal.goal), reason))]
