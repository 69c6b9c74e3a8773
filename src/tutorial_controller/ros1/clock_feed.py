"""/clock for the control thread's ``control.step_waiter.StepWaiter`` on rospy: ``step_waiter(period_ns,
tuning)`` makes the waiter, on sim time with a ``ClockFeed`` that hands it every /clock message.

The feed subscribes /clock (rospy's own /clock connection, so the messages are read once). Tuned
(``tuning.clock.ClockBatching``), the kernel also wakes rospy's receive thread once per step, not once per
message: the receive thread sets the socket's low-water mark to the messages still to come before the next
step (at most one control period of them; without a goal one period, so a goal never waits longer than that
for its second step). Only the receive thread sets the mark, after each batch: a mark lowered while a read
waits does not shorten that read (Linux fixed its target when it began), so one set from the control thread
could only come late. On wall time the waiter waits with the time left to the step as its timeout.
"""
import rospy
from rosgraph_msgs.msg import Clock

from tutorial_controller.control.step_waiter import StepWaiter
from tutorial_controller.control.timing import ClockMessagePeriod, messages_until
from tutorial_controller.ros1.tuning.clock import CLOCK_MESSAGE_BYTES, ClockBatching


def nanoseconds(t):
    return t.secs * 1000000000 + t.nsecs


def step_waiter(period_ns, tuning, use_sim_time=None):
    """The waiter (and, on sim time, its /clock feed, kept alive by the subscription)."""
    if use_sim_time is None:
        use_sim_time = bool(rospy.get_param('/use_sim_time', False))
    waiter = StepWaiter(period_ns, use_sim_time, lambda: nanoseconds(rospy.get_rostime()))
    if use_sim_time:
        waiter.feed = ClockFeed(waiter, tuning)
    return waiter


class ClockFeed(object):
    def __init__(self, waiter, tuning):
        self._waiter = waiter
        self._mark = None          # messages per wake-up last set
        self._clock_period = ClockMessagePeriod(CLOCK_MESSAGE_BYTES)
        subscriber = rospy.Subscriber('/clock', Clock, self._on_clock, queue_size=1, tcp_nodelay=True)
        self._batching = ClockBatching(tuning, subscriber)

    # --- the receive thread of /clock --------------------------------------------------------------
    def _on_clock(self, msg):
        self._waiter.on_clock(nanoseconds(msg.clock), then=self._set_mark if self._batching.on else None)

    def _set_mark(self, now, due):
        """With the waiter's condition held: the receive thread's next wake-up at the next step."""
        received = self._batching.bytes_received()
        if received is None:
            return
        period_ns = self._waiter.period_ns
        self._clock_period.observe(now, received)
        clock_period = self._clock_period.period_ns
        most = max(1, period_ns // clock_period) if clock_period else 1
        if due is not None and now >= due:   # this message wakes the step; the mark is for the next one
            due += (now - due) // period_ns * period_ns + period_ns
        mark = messages_until(due, now, clock_period, most)
        if mark != self._mark:
            self._batching.set_mark(mark)
            self._mark = mark
