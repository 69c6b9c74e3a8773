"""The control thread of the action servers: woken when ROS time reaches the next step, not on every tick.

``StepClock`` is the control thread's alarm clock. ``wait(due_ns, wall_timeout)`` returns once ROS time
has reached ``due_ns`` (None: no step due), once ``wall_timeout`` wall seconds have passed (the liveness
check must run when ROS time stops), or once ``wake()`` is called (a goal came, shutdown).

- On simulated time it listens to /clock itself (a second subscriber on rospy's own /clock connection,
  so the messages are read once) and notifies the control thread only when a message reaches the step.
  It also sets the connection socket's receive low-water mark (``SO_RCVLOWAT``) to the bytes of the
  messages still to come before the next step (at most one control period of them): the kernel then wakes
  rospy's receive thread once per step instead of once per message, and rospy deserializes only the last
  message of each batch (its queue size is 1). Without a goal the mark is one control period of messages,
  so a goal arriving never waits longer than one period for its second step.
  Only the receive thread sets the mark, after each batch, before it reads again. A mark lowered while a
  read waits does not shorten that read: Linux fixed its target (the old mark) when the read began, and
  wakes it only when a new mark's worth of bytes has come, so it returns after the first multiple of the
  new mark past the old one (a 9-message mark under a 10-message read: 18 messages, a lost step; seen
  after every goal taken off the step grid during a goal flood). Set from the control thread, a mark
  could only ever come late, so the control thread does not set it. Lacking the internals
  (``rospy_internals``), it says so once and reads every message, still waking the control thread only
  when a step is due.
- The clock's own evidence of a restart: a message more than ``BACKWARDS_TOLERANCE_NS`` older than the
  latest seen is a jump back (``take_jump``). Goal stamps from other clients are no evidence.
- On wall time (no /use_sim_time) it waits on a condition with the time left to the step as timeout.
- ``pace()``: ROS s per wall s of this process's ROS time lately (``control.timing.ClockPace`` over the
  /clock batches as they were handled; 1.0 on wall time), for ``readings.Readings``' age bound.

``run_control_loop(lock, clock, plan, tick)`` runs until ``plan`` says stop: ``plan()`` (under ``lock``)
returns ``(due_ns, wall_timeout, stop)``; after each wait, ``tick()`` runs under ``lock``.
"""
import threading
import time

import rospy

from tutorial_controller.control.timing import ClockPace, ClockPeriod, messages_until
from tutorial_controller.ros import rospy_internals

BACKWARDS_TOLERANCE_NS = 5000000   # 5 ms: one publisher's /clock never goes back; a restart goes back to 0
CLOCK_MESSAGE_BYTES = 12           # a serialized rosgraph_msgs/Clock: 4-byte length + secs + nsecs


def _ns(t):
    return t.secs * 1000000000 + t.nsecs


class StepClock(object):
    def __init__(self, period_ns, use_sim_time=None):
        self.period_ns = int(period_ns)
        if use_sim_time is None:
            use_sim_time = bool(rospy.get_param('/use_sim_time', False))
        self.use_sim_time = use_sim_time
        self._cond = threading.Condition()
        self._due = None
        self._woken = False
        self._latest = None
        self._jump = None          # rospy.Time of a jump back not yet taken
        self._batching = True      # the low-water mark is usable
        self._mark = None          # messages per wake-up last set
        self._clock_period = ClockPeriod(CLOCK_MESSAGE_BYTES)
        self._pace = ClockPace()
        self._sub = None
        if use_sim_time:
            from rosgraph_msgs.msg import Clock
            self._sub = rospy.Subscriber('/clock', Clock, self._on_clock, queue_size=1, tcp_nodelay=True)

    # --- the receive thread of /clock --------------------------------------------------------------
    def _on_clock(self, msg):
        now = _ns(msg.clock)
        wall = time.monotonic()
        with self._cond:
            self._pace.observe(wall, now)
            if self._latest is not None and now < self._latest - BACKWARDS_TOLERANCE_NS:
                self._jump = msg.clock
                self._cond.notify_all()
            self._latest = now
            if self._batching:
                self._set_mark(now)
            if self._due is not None and now >= self._due:
                self._cond.notify_all()

    def _set_mark(self, now):
        """Called by the receive thread with ``_cond`` held: its next wake-up at the next step."""
        try:
            self._clock_period.observe(now, rospy_internals.bytes_received(self._sub))
            clock_period = self._clock_period.period_ns
            most = max(1, self.period_ns // clock_period) if clock_period else 1
            due = self._due
            if due is not None and now >= due:   # this message wakes the step; the mark is for the next one
                due += (now - due) // self.period_ns * self.period_ns + self.period_ns
            mark = messages_until(due, now, clock_period, most)
            if mark != self._mark:
                rospy_internals.set_receive_low_water(self._sub, mark * CLOCK_MESSAGE_BYTES)
                self._mark = mark
        except rospy_internals.InternalsMissing as error:
            self._batching = False
            rospy_internals.report_missing(error)

    # --- the control thread ------------------------------------------------------------------------
    def wait(self, due_ns, wall_timeout):
        deadline = None if wall_timeout is None else time.monotonic() + wall_timeout
        with self._cond:
            self._due = due_ns
            while not self._woken and self._jump is None:
                now = _ns(rospy.get_rostime())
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
        """The time ROS time jumped back to (rospy.Time), once, or None."""
        with self._cond:
            jump, self._jump = self._jump, None
            return jump

    def forget_latest(self):
        """After a jump was handled from elsewhere (the control step saw the clock go back)."""
        with self._cond:
            self._latest = None


def run_control_loop(lock, clock, plan, tick):
    while not rospy.is_shutdown():
        with lock:
            due_ns, wall_timeout, stop = plan()
        if stop:
            return
        clock.wait(due_ns, wall_timeout)
        with lock:
            tick()
