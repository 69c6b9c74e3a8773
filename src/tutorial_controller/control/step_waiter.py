"""How the control thread waits for its next step, pure: woken when ROS time reaches the step, not on every tick.

``StepWaiter(period_ns, use_sim_time, ros_now_ns)``: ``wait(due_ns, wall_timeout)`` returns once ROS time has
reached ``due_ns`` (None: no step due), once ``wall_timeout`` wall seconds have passed (liveness must be
checked when ROS time stops), or once ``wake()`` is called (a goal came, shutdown). ``now_ns()`` is this
clock's ROS time and ``take_jump()`` the time ROS time jumped back to (once), or None: the clock is the one
detector of a restart (``timing.JumpDetector``), and its time and its jumps come from the same messages.
``pace()``: ROS s per wall s lately (``timing.TimeFactorMeter``; 1.0 on wall time), for the readings' age bound.

On simulated time a middleware's /clock feed (``ros1.clock_feed``, ``ros2.clock_feed``) hands every message to
``on_clock(now_ns, wall, then)``, which notifies the control thread only when a message reaches the step;
``then(now_ns, due_ns)``, called with the waiter's condition held, is the feed's own work after each message
(rospy's clock batching). On wall time ``ros_now_ns()`` is the middleware's clock, and the wait takes the
time left to the step as its timeout.
"""
import threading
import time

from tutorial_controller.control.timing import TimeFactorMeter, JumpDetector


class StepWaiter(object):
    def __init__(self, period_ns, use_sim_time, ros_now_ns):
        self.period_ns = int(period_ns)
        self.use_sim_time = bool(use_sim_time)
        self._ros_now_ns = ros_now_ns
        self._cond = threading.Condition()
        self._due = None
        self._woken = False
        self._jumps = JumpDetector()
        self._jump = None          # ns of a jump back not yet taken
        self._pace = TimeFactorMeter()

    # --- the receive thread of /clock --------------------------------------------------------------
    def on_clock(self, now, wall=None, then=None):
        wall = time.monotonic() if wall is None else wall
        with self._cond:
            self._pace.observe(wall, now)
            if self._jumps.observe(now):
                self._jump = now
                self._cond.notify_all()
            if then is not None:
                then(now, self._due)
            if self._due is not None and now >= self._due:
                self._cond.notify_all()

    # --- the control thread ------------------------------------------------------------------------
    def now_ns(self):
        with self._cond:
            now = self._now()
            if not self.use_sim_time and self._jumps.observe(now):
                self._jump = now
            return now

    def time_ns(self):
        """This clock's ROS time, for stamping a reading in a receive thread (no jump check: that is the
        control thread's, in ``now_ns``)."""
        with self._cond:
            return self._now()

    def time_s(self):
        """``time_ns`` in seconds: the clock a controller and the readings' stamps use."""
        return self.time_ns() / 1e9

    def _now(self):
        """With ``_cond`` held: the latest /clock this clock has seen on sim time (the middleware's until then)."""
        if self.use_sim_time and self._jumps.latest_ns is not None:
            return self._jumps.latest_ns
        return self._ros_now_ns()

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
