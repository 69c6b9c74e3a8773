"""The control thread's alarm clock and its ROS time: woken when ROS time reaches the next step, not on every tick.

``StepClock(period_ns, tuning)``: ``wait(due_ns, wall_timeout)`` returns once ROS time has reached ``due_ns``
(None: no step due), once ``wall_timeout`` wall seconds have passed (liveness must be checked when ROS time
stops), or once ``wake()`` is called (a goal came, shutdown). ``now_ns()`` is this clock's ROS time and
``take_jump()`` the time ROS time jumped back to (once), or None: the clock is the one detector of a restart
(``control.timing.JumpDetector``), and its time and its jumps come from the same messages. ``pace()``: ROS s per
wall s lately (``control.timing.ClockPace``; 1.0 on wall time), for the readings' age bound.

On simulated time it subscribes /clock (rospy's own /clock connection, so the messages are read once) and
notifies the control thread only when a message reaches the step. Tuned (``tuning.clock.ClockBatching``), the
kernel also wakes rospy's receive thread once per step, not once per message: the receive thread sets the
socket's low-water mark to the messages still to come before the next step (at most one control period of
them; without a goal one period, so a goal never waits longer than that for its second step). Only the
receive thread sets the mark, after each batch: a mark lowered while a read waits does not shorten that
read (Linux fixed its target when it began), so one set from the control thread could only come late.
On wall time it waits on a condition with the time left to the step as timeout. The waiting, the jumps and
the pace are ``control.step_alarm.StepAlarm``'s (the rclpy adapter's clock is the same alarm).
"""
import rospy
from rosgraph_msgs.msg import Clock

from tutorial_controller.control.step_alarm import StepAlarm
from tutorial_controller.control.timing import ClockPeriod, messages_until
from tutorial_controller.ros1.tuning.clock import CLOCK_MESSAGE_BYTES, ClockBatching


def _ns(t):
    return t.secs * 1000000000 + t.nsecs


class StepClock(StepAlarm):
    def __init__(self, period_ns, tuning, use_sim_time=None):
        if use_sim_time is None:
            use_sim_time = bool(rospy.get_param('/use_sim_time', False))
        StepAlarm.__init__(self, period_ns, use_sim_time, lambda: _ns(rospy.get_rostime()))
        self._mark = None          # messages per wake-up last set
        self._clock_period = ClockPeriod(CLOCK_MESSAGE_BYTES)
        self._batching = None
        if use_sim_time:
            sub = rospy.Subscriber('/clock', Clock, self._on_clock, queue_size=1, tcp_nodelay=True)
            self._batching = ClockBatching(tuning, sub)

    # --- the receive thread of /clock --------------------------------------------------------------
    def _on_clock(self, msg):
        self.on_clock(_ns(msg.clock))

    def _after_clock(self, now):
        if self._batching.on:
            self._set_mark(now)

    def _set_mark(self, now):
        """With ``_cond`` held: the receive thread's next wake-up at the next step."""
        received = self._batching.bytes_received()
        if received is None:
            return
        self._clock_period.observe(now, received)
        clock_period = self._clock_period.period_ns
        most = max(1, self.period_ns // clock_period) if clock_period else 1
        due = self._due
        if due is not None and now >= due:   # this message wakes the step; the mark is for the next one
            due += (now - due) // self.period_ns * self.period_ns + self.period_ns
        mark = messages_until(due, now, clock_period, most)
        if mark != self._mark:
            self._batching.set_mark(mark)
            self._mark = mark
