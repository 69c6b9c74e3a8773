"""How the control thread waits for its next step when it takes /clock itself, pure: no callback per /clock
message (``StepWaiter``'s push design costs one Python call per message, 1000 a simulated second).

``PulledStepWaiter(period_ns, source)`` has ``StepWaiter``'s interface (``wait(due_ns, wall_timeout)``,
``wake()``, ``now_ns()``, ``time_ns()``, ``time_s()``, ``take_jump()``, ``pace()``), so the control loop
runs on either. The ``source`` is the middleware's (``ros2.clock_feed``): a /clock subscription that keeps
only the newest message and that nothing else reads, with

``take()``
    The newest /clock message's time (ns) not taken yet, or None; never blocks. ``from_any_thread``: whether
    another thread than the waiting one may take (else ``time_ns`` there gives the last time taken).
``block(timeout_s, for_message)``
    Returns after ``timeout_s`` wall s, at ``trigger()`` (from any thread), or, with ``for_message``, once a
    /clock message is there to take.

The wait first takes what is there; short of the step it sleeps, on the trigger alone, until ROS time is
predicted (from the pace of the times taken) to be a margin short of the step; then it takes each
message as it comes until one reaches the step: a few takes per step instead of every message. The margin
is small (a message or so: each wait and take is a call into the middleware) plus twice how late the
sleeps have lately woken (a busy machine wakes a sleeper late; the step must not be). Without a
pace yet (the start, after a jump) it takes every message. A jump back is seen at the next take, within one
control period at most.
"""
import threading
import time

from tutorial_controller.control.timing import JumpDetector, TimeFactorMeter

MARGIN_NS = 500000       # ROS ns before the step at which the waiter starts taking every message
MARGIN_FRACTION = 0.05   # ... or this share of the period, whichever is larger (at most half the period),
                         # plus twice the sleeps' lateness
LATENESS_DECAY = 0.98    # per sleep: a late wake-up's weight on the margin fades over about a second
MIN_SLEEP_S = 0.0005     # a predicted sleep shorter than this is taken message by message instead
IDLE_BLOCK_S = 1.0       # wall s of a wait with neither a step nor a timeout, between looks
PREDICTION_WINDOW_S = 0.5   # wall s of times taken the prediction's pace is measured over
PREDICTION_MIN_S = 0.02


class PulledStepWaiter(object):
    use_sim_time = True

    def __init__(self, period_ns, source, wall=time.monotonic):
        self.period_ns = int(period_ns)
        self._source = source
        self._wall = wall
        self._base_margin_ns = max(MARGIN_NS, int(MARGIN_FRACTION * self.period_ns))
        self._lateness_s = 0.0   # a fading maximum of how late the sleeps woke (wall s; control thread)
        self._lock = threading.Lock()   # the times taken, the jump, the woken flag: any taking thread
        self._latest = None
        self._jump = None
        self._jumps = JumpDetector()
        self._woken = False
        self._prediction = TimeFactorMeter(PREDICTION_WINDOW_S, PREDICTION_MIN_S)
        self._pace = TimeFactorMeter()
        self._waiter_thread = None
        self.taken = 0   # /clock messages taken: the work done, for benches

    # --- taking --------------------------------------------------------------------------------------
    def _take(self):
        """One take: the source keeps only the newest message, so a second would find nothing (and a take
        costs a call into the middleware)."""
        with self._lock:
            now = self._source.take()
            if now is None:
                return
            self.taken += 1
            wall = self._wall()
            if self._jumps.observe(now):
                self._jump = now
            self._latest = now
            self._prediction.observe(wall, now)
            self._pace.observe(wall, now)

    def _may_take(self):
        """Whether ``now_ns``/``time_ns`` take: not in the control thread (its wait took at the wake-up, and
        any other thread's take updates the same newest time), in another where the source lets it."""
        waiter = self._waiter_thread
        if waiter is None:
            return True
        return waiter is not threading.current_thread() and self._source.from_any_thread

    # --- the control thread ------------------------------------------------------------------------------
    def wait(self, due_ns, wall_timeout):
        self._waiter_thread = threading.current_thread()
        deadline = None if wall_timeout is None else self._wall() + wall_timeout
        try:
            while True:
                self._take()
                with self._lock:
                    if self._woken or self._jump is not None:
                        return
                    latest = self._latest
                    if due_ns is not None and latest is not None and latest >= due_ns:
                        return
                    pace = self._prediction.pace()
                now = self._wall()
                remaining = None if deadline is None else deadline - now
                if remaining is not None and remaining <= 0:
                    return
                sleep = self._sleep_s(due_ns, latest, pace, now, remaining)
                if sleep is not None:
                    self._source.block(sleep, False)
                    late = self._wall() - now - sleep   # < 0: woken early, by a trigger
                    self._lateness_s = max(late, self._lateness_s * LATENESS_DECAY)
                else:
                    self._source.block(IDLE_BLOCK_S if remaining is None else remaining, True)
        finally:
            with self._lock:
                self._woken = False

    def _sleep_s(self, due_ns, latest, pace, now, remaining):
        """Wall s to sleep on the trigger alone before taking messages, or None: take them now."""
        if due_ns is None:
            return IDLE_BLOCK_S if remaining is None else remaining
        if not pace or latest is None:
            return None
        sleep = (due_ns - self.margin_ns(pace) - latest) / 1e9 / pace
        if remaining is not None:
            sleep = min(sleep, remaining)
        return sleep if sleep >= MIN_SLEEP_S else None

    def margin_ns(self, pace):
        """ROS ns short of the step at which the sleep ends."""
        margin = self._base_margin_ns + int(2e9 * self._lateness_s * pace)
        return min(margin, self.period_ns // 2)

    def wake(self):
        with self._lock:
            self._woken = True
        self._source.trigger()

    def now_ns(self):
        """The newest ROS time (0 until the first /clock message, as ROS time is on sim time before it)."""
        if self._may_take():
            self._take()
        with self._lock:
            return self._latest or 0

    def time_ns(self):
        """The newest ROS time, for stamping a reading in a receive thread (taken now where the source lets
        any thread take, else the last time the control thread took), or in the control thread."""
        if self._may_take():
            self._take()
        with self._lock:
            return self._latest or 0

    def time_s(self):
        return self.time_ns() / 1e9

    def take_jump(self):
        with self._lock:
            jump, self._jump = self._jump, None
            return jump

    def pace(self):
        with self._lock:
            return self._pace.pace()
