"""An action server's status messages, sent by its control thread.

actionlib sends the status list from a timer woken at every ROS time update, which dies when ROS time jumps
back (a simulator restart): new clients would then never see the server. Here the control thread sends it
every ``STATUS_PERIOD_S`` of ROS time (``ActionServer.publish_status``), at the first control step after it
is due while a goal runs (a wake-up off the step grid would make the /clock receive thread wake a period
late for the next step) and on time when idle. Tuned (``tuning.actions``), actionlib's own timer is stopped,
finished goals stay ``STATUS_LIST_TIMEOUT`` s in the list, and the status sent at goal transitions is
coalesced to one per ``STATUS_COALESCE_S`` wall s (``CoalescedStatus``; ``flush()`` sends one held back).
"""
import time

from tutorial_controller.ros1.tuning import CONTROLLER_STALL_GUARD, actions


STATUS_PERIOD_S = 0.2       # s of ROS time between status messages (actionlib's default 5 Hz)
STATUS_LIST_TIMEOUT = 1.0   # s of ROS time a finished goal stays in the status list (actionlib: 5 s)
STATUS_COALESCE_S = 0.05    # wall s between two status messages sent at goal transitions (actionlib: 0)


class CoalescedStatus(object):
    """Stands for actionlib's ``publish_status``: sends at once unless one went out less than
    ``interval`` wall s ago; then the next call, or ``flush()``, sends it."""

    def __init__(self, publish, interval=STATUS_COALESCE_S, wall=time.monotonic):
        self._publish, self._interval, self._wall = publish, interval, wall
        self._last = None
        self.pending = False

    def __call__(self):
        now = self._wall()
        if self._last is not None and now - self._last < self._interval:
            self.pending = True
            return
        self._last, self.pending = now, False
        self._publish()

    def flush(self):
        if self.pending:
            self()


class ActionStatus(object):
    """The status of ``server`` (an ``actionlib.ActionServer``): ``start()`` after the server's, then
    ``due_ns()`` and ``beat(now_ns)`` from the control thread."""

    def __init__(self, server, tuning):
        self._server, self._tuning = server, tuning
        self._coalesced = None
        self._due_ns = None

    def start(self):
        actions.synchronous_results(self._tuning, self._server, CONTROLLER_STALL_GUARD)
        actions.stop_status_timer(self._tuning, self._server)
        actions.bound_status(self._tuning, self._server, STATUS_LIST_TIMEOUT, self._coalesce)

    def _coalesce(self, publish):
        self._coalesced = CoalescedStatus(publish)
        return self._coalesced

    def due_ns(self):
        return self._due_ns

    def beat(self, now_ns):
        """Sends the status if it is due (or ROS time went back past it), and one held back."""
        if self._coalesced is not None:
            self._coalesced.flush()
        due = self._due_ns
        period_ns = int(STATUS_PERIOD_S * 1e9)
        if due is None or now_ns >= due or now_ns < due - 2 * period_ns:
            self._server.publish_status()
            self._due_ns = now_ns + period_ns

    def after_jump(self, now):
        """ROS time jumped back to ``now`` (a rospy.Time): the next status goes out at once."""
        actions.forget_cancels_after(self._tuning, self._server, now)
        self._due_ns = None
