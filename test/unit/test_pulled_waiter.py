"""The pulled step waiter (``control.pulled_waiter``) on a source the test drives (no middleware): a /clock
publisher thread at 1 kHz of ROS time in real time, the waiter taking the newest message itself."""
import threading
import time

from tutorial_controller.control.pulled_waiter import PulledStepWaiter

MS = 1000000
PERIOD_NS = 10 * MS


class ClockSource(object):
    """KEEP_LAST 1: the newest time not taken yet; ``block`` wakes at a message, a trigger or a timeout."""
    from_any_thread = True

    def __init__(self):
        self._cond = threading.Condition()
        self._newest = None
        self._triggered = False
        self.blocks = {True: 0, False: 0}

    def publish(self, ns):
        with self._cond:
            self._newest = ns
            self._cond.notify_all()

    def take(self):
        with self._cond:
            newest, self._newest = self._newest, None
            return newest

    def block(self, timeout_s, for_message):
        self.blocks[for_message] += 1
        with self._cond:
            self._cond.wait_for(lambda: self._triggered or (for_message and self._newest is not None), timeout_s)
            self._triggered = False

    def trigger(self):
        with self._cond:
            self._triggered = True
            self._cond.notify_all()


class Publisher(object):
    """/clock at 1 kHz of ROS time, paced at real time from ``start_ns``."""

    def __init__(self, source, start_ns=0):
        self.source, self.start_ns = source, start_ns
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self):
        begin, k = time.monotonic(), 0
        while not self._stop.wait(max(0.0, begin + k * 0.001 - time.monotonic())):
            self.source.publish(self.start_ns + k * MS)
            k += 1

    def stop(self):
        self._stop.set()
        self._thread.join()


def test_before_any_clock_ros_time_is_zero():
    waiter = PulledStepWaiter(PERIOD_NS, ClockSource())
    assert waiter.now_ns() == 0 and waiter.time_s() == 0.0
    waiter.wait(PERIOD_NS, 0.05)   # no /clock: the wall timeout ends the wait
    assert waiter.now_ns() == 0


def test_steps_are_reached_with_few_wake_ups_once_the_pace_is_known():
    source = ClockSource()
    waiter = PulledStepWaiter(PERIOD_NS, source)
    publisher = Publisher(source)
    try:
        due = PERIOD_NS
        for _ in range(60):   # 0.6 s: the pace is known after the first 20 ms
            waiter.wait(due, 1.0)
            assert waiter.now_ns() >= due
            due += PERIOD_NS
        assert waiter.pace() is not None and 0.5 < waiter.pace() < 2.0
    finally:
        publisher.stop()
    # a push design takes all 600 messages; the pulled one a few per step
    assert waiter.taken < 0.6 * 600, waiter.taken
    assert source.blocks[False] > 30   # the sleep phase ran


def test_a_wake_ends_the_wait_at_once_and_is_kept_for_the_next_wait():
    source = ClockSource()
    waiter = PulledStepWaiter(PERIOD_NS, source)
    publisher = Publisher(source)
    try:
        start = time.monotonic()
        threading.Timer(0.05, waiter.wake).start()
        waiter.wait(None, 5.0)   # no step due: only the wake ends it
        assert time.monotonic() - start < 1.0
        waiter.wake()
        start = time.monotonic()
        waiter.wait(waiter.now_ns() + 1000 * MS, 5.0)
        assert time.monotonic() - start < 0.5
    finally:
        publisher.stop()


def test_a_jump_back_ends_the_wait_and_is_taken_once():
    source = ClockSource()
    waiter = PulledStepWaiter(PERIOD_NS, source)
    source.publish(50000 * MS)
    assert waiter.now_ns() == 50000 * MS
    publisher = Publisher(source, start_ns=0)   # a new simulation, from 0
    try:
        start = time.monotonic()
        waiter.wait(50000 * MS + PERIOD_NS, 5.0)
        assert time.monotonic() - start < 1.0
        assert waiter.take_jump() is not None and waiter.take_jump() is None
        assert waiter.now_ns() < 1000 * MS
    finally:
        publisher.stop()


class LateWakingSource(ClockSource):
    """A busy machine: every sleep on the trigger alone wakes ``late_s`` after its timeout."""

    def __init__(self, late_s):
        super(LateWakingSource, self).__init__()
        self.late_s = late_s

    def block(self, timeout_s, for_message):
        super(LateWakingSource, self).block(timeout_s, for_message)
        if not for_message:
            time.sleep(self.late_s)


def test_sleeps_that_wake_late_widen_the_margin_so_that_the_steps_are_not_late():
    period_ns, late_s = 50 * MS, 0.006
    source = LateWakingSource(late_s)
    waiter = PulledStepWaiter(period_ns, source)
    assert waiter.margin_ns(1.0) == 2.5 * MS   # a twentieth of the period until a sleep is seen late
    publisher = Publisher(source)
    message_waits = []
    try:
        due = period_ns
        for _ in range(20):
            before = source.blocks[True]
            waiter.wait(due, 2.0)
            assert waiter.now_ns() >= due
            message_waits.append(source.blocks[True] - before)
            due += period_ns
    finally:
        publisher.stop()
    assert waiter.margin_ns(1.0) >= 2 * late_s * 1e9 * 0.9
    # the late wake-ups came short of the step, which was then reached message by message; a sleep to
    # 2.5 ms short of it would have woken 3.5 ms past it, with no message left to wait for
    message_waits.sort()
    assert message_waits[len(message_waits) // 2] >= 1, message_waits
