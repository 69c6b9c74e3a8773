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
On wall time it waits on a condition with the time left to the step as timeout.
"""
import threading
import time

import rospy

from tutorial_controller.control.timing import ClockPace, ClockPeriod, JumpDetector, messages_until
from tutorial_controller.ros.tuning.clock import CLOCK_MESSAGE_BYTES, ClockBatching


def _ns(t):
    return t.secs * 1000000000 + t.nsecs


class StepClock(object):
    def __init__(self, period_ns, tuning, use_sim_time=None):
        self.period_ns = int(period_ns)
        if use_sim_time is None:
            use_sim_time = bool(rospy.get_param('/use_sim_time', False))
        self.use_sim_time = use_sim_time
        self._cond = threading.Condition()
        self._due = None
        self._woken = False
        self._jumps = JumpDetector()
        self._jump = None          # ns of a jump back not yet taken
        self._mark = None          # messages per wake-up last set
        self._clock_period = ClockPeriod(CLOCK_MESSAGE_BYTES)
        self._pace = ClockPace()
        self._batching = None
        if use_sim_time:
            from rosgraph_msgs.msg import Clock
            sub = rospy.Subscriber('/clock', Clock, self._on_clock, queue_size=1, tcp_nodelay=True)
            self._batching = ClockBatching(tuning, sub)

    # --- the receive thread of /clock --------------------------------------------------------------
    def _on_clock(self, msg):
        now = _ns(msg.clock)
        wall = time.monotonic()
        with self._cond:
            self._pace.observe(wall, now)
            if self._jumps.observe(now):
                self._jump = now
                self._cond.notify_all()
            if self._batching.on:
                self._set_mark(now)
            if self._due is not None and now >= self._due:
                self._cond.notify_all()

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

    # --- the control thread ------------------------------------------------------------------------
    def now_ns(self):
        with self._cond:
            now = self._now()
            if not self.use_sim_time and self._jumps.observe(now):
                self._jump = now
            return now

    def _now(self):
        """With ``_cond`` held: the latest /clock this clock has seen on sim time (rospy's until then)."""
        if self.use_sim_time and self._jumps.latest_ns is not None:
            return self._jumps.latest_ns
        return _ns(rospy.get_rostime())

    def wait(self, due_ns, wall_timeout):
        deadline = None if wall_timeout is None else time.monotonic() + wall_timeout
        with self._cond:
            self._due = due_ns
            while not self._woken and self._jump is None:
                now = self._now()
                if due_ns is not None and now >= due_ns:
                    break
                timeout = None if deadline is None else deadline - time.monotonic()
                if not self.use_sim_time and due_ns is not None:
                    to_step = (due_ns - now) / 1e9
                    timeout = to_step if timeout is None else min(timeout, to_step)
                if timeout is not None and timeout <= 0:
                    break
                self._cond.wait(timeout)
            self._woken = False

    def wake(self):
        with self._cond:
            self._woken = True
            self._cond.notify_all()

    def pace(self):
        if not self.use_sim_time:
            return 1.0
        with self._cond:
            return self._pace.pace()

    def take_jump(self):
        """The time (ns) ROS time jumped back to, once, or None."""
        with self._cond:
            jump, self._jump = self._jump, None
            return jump
