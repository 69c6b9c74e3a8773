"""What the dashboard knows, as plain data (pure, no rospy): the goals of an action server as its topics
tell them, the record of the last servo step with its figures, AIR-2's path on the unrolled tank.
The node feeds them from ROS callbacks and sends their ``snapshot``s to the page as JSON.
"""
import collections
import math
import threading

from tutorial_controller.air2.unrolled import unroll
from tutorial_controller.dashboard.step_metrics import step_metrics

TERMINAL = ('PREEMPTED', 'SUCCEEDED', 'ABORTED', 'REJECTED', 'RECALLED', 'LOST')
# a ROS 2 goal status (action_msgs/GoalStatus) by the name the page shows for its ROS 1 counterpart:
# ACCEPTED is PENDING, EXECUTING ACTIVE, CANCELING PREEMPTING, CANCELED PREEMPTED
ROS2_STATE_NAMES = {0: 'UNKNOWN', 1: 'PENDING', 2: 'ACTIVE', 3: 'PREEMPTING', 4: 'SUCCEEDED', 5: 'PREEMPTED',
                    6: 'ABORTED'}


class GoalLog(object):
    """The last ``keep`` goals of one action server, whoever sent them: their target (from the goal topic),
    state and text (from the status and result topics). A terminal state is never overwritten by a late
    status message of the same goal. Every ``on_*`` returns whether anything shown changed."""

    def __init__(self, keep=6):
        self._lock = threading.Lock()
        self._goals = collections.OrderedDict()   # goal id -> dict, oldest first
        self.keep = keep

    def _entry(self, goal_id):
        goal = self._goals.get(goal_id)
        if goal is None:
            goal = self._goals[goal_id] = {'id': goal_id, 'target': None, 'stamp': None, 'state': 'PENDING',
                                           'text': ''}
            while len(self._goals) > self.keep:
                self._goals.popitem(last=False)
        return goal

    def on_goal(self, goal_id, stamp, target):
        with self._lock:
            goal = self._entry(goal_id)
            goal['stamp'], goal['target'] = stamp, target
            return True

    def _update(self, goal_id, state, text, create):
        if goal_id not in self._goals and not create:
            return False
        goal = self._entry(goal_id)
        if goal['state'] in TERMINAL or (goal['state'], goal['text']) == (state, text):
            return False
        goal['state'], goal['text'] = state, text
        return True

    def on_status(self, statuses):
        """``statuses``: (goal id, state name, text) of one status array. Goals heard of only through a
        status (sent before the dashboard started) are added while active, not when long finished."""
        with self._lock:
            changed = False
            for goal_id, state, text in statuses:
                changed = self._update(goal_id, state, text, create=state not in TERMINAL) or changed
            return changed

    def on_result(self, goal_id, state, text):
        with self._lock:
            return self._update(goal_id, state, text, create=True)

    def forget(self):
        with self._lock:
            self._goals.clear()

    def snapshot(self):
        """The goals, newest first."""
        with self._lock:
            return [dict(goal) for goal in reversed(self._goals.values())]

    def active(self):
        """The newest goal that is not terminal, or None."""
        return next((goal for goal in self.snapshot() if goal['state'] not in TERMINAL), None)


class StepRecord(object):
    """(t, setpoint, position) samples of the current servo step, i.e. since the setpoint last changed
    (or ROS time jumped back); ``figures()`` are the step metrics of the package's ``step_metrics``.
    Past ``max_samples`` every other sample is dropped, so a long goal keeps its shape in bounded memory."""

    def __init__(self, max_samples=2000):
        self._lock = threading.Lock()
        self.max_samples = max_samples
        self._times, self._positions = [], []
        self._setpoint = self._start = self._last = None
        self._version = 0

    def add(self, t, setpoint, position):
        with self._lock:
            new_step = (self._setpoint is None or setpoint != self._setpoint
                        or (self._times and t < self._times[-1]))
            if new_step:
                # the step starts where the servo was when the setpoint changed
                self._start = self._last if self._last is not None and self._times and t >= self._times[-1] \
                    else position
                self._setpoint, self._times, self._positions = setpoint, [], []
            self._times.append(t)
            self._positions.append(position)
            self._last = position
            if len(self._times) > self.max_samples:
                self._times, self._positions = self._times[::2], self._positions[::2]
            self._version += 1

    @property
    def version(self):
        """Changes with every sample: the node recomputes the figures only when it moved."""
        return self._version

    def figures(self):
        """The step metrics (rise_time, overshoot_pct, settling_time, steady_state_error, ...) with the
        duration recorded, or None before two samples."""
        with self._lock:
            if len(self._times) < 2:
                return None
            times, positions = list(self._times), list(self._positions)
            setpoint, start = self._setpoint, self._start
        figures = step_metrics(times, positions, start=start, setpoint=setpoint)
        figures['duration'] = times[-1] - times[0]
        return figures


class UnrolledPath(object):
    """AIR-2's positions on the tank unrolled flat (``air2.unrolled``, as the experiment's plot draws them),
    a point kept each time the robot moved ``min_step`` m; new points wait in ``pending`` for the next frame."""

    def __init__(self, tank_radius, min_step=0.002, max_points=20000):
        self.tank_radius = tank_radius
        self.min_step = min_step
        self._lock = threading.Lock()
        self.points = collections.deque(maxlen=max_points)
        self._pending = []

    def add(self, x, y, z):
        along, up = unroll(x, y, z, self.tank_radius)
        point = (round(float(along), 5), round(float(up), 5))
        with self._lock:
            if self.points and math.hypot(point[0] - self.points[-1][0], point[1] - self.points[-1][1]) < self.min_step:
                return False
            self.points.append(point)
            self._pending.append(point)
            return True

    def take(self):
        """The points added since the last take."""
        with self._lock:
            pending, self._pending = self._pending, []
            return pending

    def clear(self):
        with self._lock:
            self.points.clear()
            self._pending = []

    def snapshot(self):
        with self._lock:
            return list(self.points)


def finite_or_none(value):
    """JSON has no NaN or infinity: such a figure goes to the page as null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def json_figures(figures):
    return None if figures is None else {k: finite_or_none(v) for k, v in figures.items()}
