"""When a controller steps. Pure (no rospy): times are integer nanoseconds
of ROS time and float seconds of wall time, so the rules are tested without a master.

``StepGrid(period_ns)``
    The control steps of one goal on a fixed grid of ROS time: ``start(now)`` after a goal's first step,
    ``due_ns`` the next step, ``is_due(now)``, ``advance(now)`` after a step (the next grid point after
    ``now``: a step missed because the controller fell behind is skipped, not run back to back),
    ``wake_up_ns(status_due_ns)`` the control thread's next wake-up (the step's while steps run).
``messages_until(due_ns, now_ns, clock_period_ns, most)``
    How many more /clock messages until ROS time reaches ``due_ns`` (at least 1, at most ``most``).
``ClockMessagePeriod``
    The /clock message period, estimated from the times seen and the bytes received between them.
``JumpDetector``
    The one test of a restart: a clock that goes back by more than ``JUMP_TOLERANCE_NS`` (one publisher's
    /clock never goes back; a restarted simulator's starts again near 0).
``TimeFactorMeter``
    How fast this process's ROS time runs: ROS s per wall s over the last ``PACE_WINDOW_S`` of /clock
    messages as they were handled (``observe(wall, ros_ns)``), once ``PACE_MIN_S`` of them were seen
    and while ROS time went forward over them; else None.
"""
import collections

NS = 1000000000
JUMP_TOLERANCE_NS = 5000000   # 5 ms
PACE_WINDOW_S = 2.0     # wall s of /clock messages the pace of ROS time is measured over
PACE_MIN_S = 0.25       # wall s of them needed before the pace is trusted


class StepGrid(object):
    def __init__(self, period_ns):
        if not period_ns > 0:
            raise ValueError('period must be > 0 ns, got %r' % (period_ns,))
        self.period_ns = int(period_ns)
        self.due_ns = None   # None: no goal running

    def start(self, now_ns):
        """A goal's first step ran at ``now_ns``: the next one is a period later."""
        self.due_ns = int(now_ns) + self.period_ns

    def stop(self):
        self.due_ns = None

    def is_due(self, now_ns):
        return self.due_ns is not None and now_ns >= self.due_ns

    def advance(self, now_ns):
        """A step ran at ``now_ns`` (>= ``due_ns``): the next grid point after it."""
        missed = (int(now_ns) - self.due_ns) // self.period_ns
        self.due_ns += (max(missed, 0) + 1) * self.period_ns

    def wake_up_ns(self, status_due_ns):
        """When the control thread wakes next: at the next step while steps run, even when the status
        heartbeat (``status_due_ns``) is due first; else at the status's. The /clock receive thread
        expects the next wake-up a period after the last (``ros1.clock_feed``), so one off the step grid
        would have it wake a period late for the next step; the status goes out at the first step after it
        is due instead."""
        return self.due_ns if self.due_ns is not None else status_due_ns


def messages_until(due_ns, now_ns, clock_period_ns, most):
    """/clock messages still to come before ROS time reaches ``due_ns`` (1 when unknown or due already)."""
    if not clock_period_ns:
        return 1
    if due_ns is None:
        return int(most)
    remaining = due_ns - now_ns
    if remaining <= 0:
        return 1
    return int(max(1, min(most, -(-remaining // clock_period_ns))))


class ClockMessagePeriod(object):
    """The period of /clock messages: the ROS time between two observations over the messages received
    in between (counted from bytes: a serialized rosgraph_msgs/Clock is ``message_bytes`` on the wire)."""

    def __init__(self, message_bytes=12):
        self.message_bytes = message_bytes
        self.period_ns = None
        self._last = None   # (time ns, bytes received)

    def observe(self, now_ns, bytes_received):
        last, self._last = self._last, (now_ns, bytes_received)
        if last is None:
            return self.period_ns
        messages = (bytes_received - last[1]) // self.message_bytes
        elapsed = now_ns - last[0]
        if messages > 0 and elapsed > 0:
            self.period_ns = elapsed // messages
        elif elapsed < 0 or bytes_received < last[1]:   # a jump back, a new connection: learn afresh
            self.period_ns = None
        return self.period_ns


class JumpDetector(object):
    def __init__(self, tolerance_ns=JUMP_TOLERANCE_NS):
        self.tolerance_ns = tolerance_ns
        self.latest_ns = None

    def observe(self, now_ns):
        """True when ``now_ns`` is a jump back from the latest time seen."""
        jumped = self.latest_ns is not None and now_ns < self.latest_ns - self.tolerance_ns
        self.latest_ns = now_ns
        return jumped


class TimeFactorMeter(object):
    """See the module docstring. Not thread-safe: its owner serializes ``observe`` and ``pace``."""

    def __init__(self, window_s=PACE_WINDOW_S, min_s=PACE_MIN_S):
        self.window_s, self.min_s = window_s, min_s
        self._seen = collections.deque()   # (wall s, ROS ns)

    def observe(self, wall, ros_ns):
        seen = self._seen
        if seen and ros_ns < seen[-1][1]:   # a jump back: the old world's pace says nothing of the new
            seen.clear()
        seen.append((wall, ros_ns))
        while wall - seen[0][0] > self.window_s:
            seen.popleft()

    def pace(self):
        if len(self._seen) < 2:
            return None
        (wall0, ros0), (wall1, ros1) = self._seen[0], self._seen[-1]
        if wall1 - wall0 < self.min_s:
            return None
        return (ros1 - ros0) / 1e9 / (wall1 - wall0)
