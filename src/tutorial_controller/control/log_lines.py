"""Log lines off the control path: a budget per kind of line, and a thread that writes them.

A log line takes milliseconds (rosout's serialization, the log file), and a terminal that stops reading
(Ctrl-S, a paused or slow remote terminal) holds the thread that writes it until it reads again. So a
loop or a middleware callback hands its lines to ``LineWriter``, a thread that writes them (the control
server's goal ends, the action client's lines, the servo simulator's warnings). ``LogLines(name, write)`` keeps
at most one line per ``period`` wall s for each reason (``LogBudget``, keyed by the line's kind and its text
with the numbers left out: ``reason_of``), so a burst of refused goals says every distinct reason at once;
the lines of a reason left out are summed up in one line at the end of its period, under that reason. It
hands them to its ``LineWriter``, which calls ``write(error, text)``; at most ``most`` wait, the rest are
counted in ``dropped``. No middleware here: the adapter supplies ``write``.
"""
import collections
import heapq
import re
import threading
import time

LOG_PERIOD_S = 1.0      # wall s: at most one line per kind of goal end


class LogBudget(object):
    """At most one line per ``period`` s of ``clock`` (wall s by default) for each kind; the lines left out
    are counted into the next. A clock that went back (ROS time at a simulator restart) lets the next line
    out at once, as rospy's ``log*_throttle`` does."""

    def __init__(self, period=LOG_PERIOD_S, clock=time.monotonic):
        self.period, self._clock = period, clock
        self._last, self._left_out = {}, {}

    def take(self, kind):
        """(True, lines left out since the last one) when a line may go out now, else (False, None)."""
        now = self._clock()
        last = self._last.get(kind)
        if last is None or now - last >= self.period or now < last:
            self._last[kind] = now
            return True, self._left_out.pop(kind, 0)
        self._left_out[kind] = self._left_out.get(kind, 0) + 1
        return False, None


NUMBER = re.compile(r'[-+]?(?:(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)?|nan|inf)', re.IGNORECASE)


def reason_of(kind, text):
    """A line's budget key: its kind and its text with every number (nan and inf included) left out, so that
    "goal 4 rejected: ... outside ..." and "goal -4 rejected: ... outside ..." share one reason."""
    return kind, NUMBER.sub('#', text)


class LineWriter(object):
    """Calls queued with ``put(function, *args)`` run in order in a thread of its own (``start()``), and
    calls scheduled with ``put_at(wall, function)`` once the monotonic clock reaches ``wall``;
    ``flush(timeout)`` waits (wall s) until every queued one ran and says whether they all did."""

    def __init__(self, name, most=1000):
        self._name, self._most = name, most
        self._cond = threading.Condition()
        self._lines = collections.deque()
        self._later = []   # heap of (wall, sequence, function)
        self._sequence = 0
        self._writing = False
        self.dropped = 0

    def start(self):
        thread = threading.Thread(target=self._run, name=self._name)
        thread.daemon = True
        thread.start()

    def put(self, function, *args):
        with self._cond:
            if len(self._lines) >= self._most:
                self.dropped += 1
                return
            self._lines.append((function, args))
            self._cond.notify_all()

    def put_at(self, wall, function):
        with self._cond:
            self._sequence += 1
            heapq.heappush(self._later, (wall, self._sequence, function))
            self._cond.notify_all()

    def _run(self):
        while True:
            with self._cond:
                while not self._lines:
                    if self._later and self._later[0][0] <= time.monotonic():
                        self._lines.append((heapq.heappop(self._later)[2], ()))
                        break
                    self._cond.wait(self._later[0][0] - time.monotonic() if self._later else None)
                function, args = self._lines.popleft()
                self._writing = True
            try:
                function(*args)
            finally:
                with self._cond:
                    self._writing = False
                    self._cond.notify_all()

    def flush(self, timeout):
        deadline = time.monotonic() + timeout
        with self._cond:
            while self._lines or self._writing:
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._cond.wait(left)
        return True


class LogLines(object):
    """Goal-end lines under a budget per reason, written off the caller's thread by ``write(error, text)``."""

    def __init__(self, name, write, period=LOG_PERIOD_S, clock=time.monotonic):
        self._budget = LogBudget(period, clock)
        self._clock = clock
        self._lock = threading.Lock()   # ``line`` may come from more than one thread (a leaf lock)
        self._writer = LineWriter(name)
        self._write = write
        self._left_out = {}   # reason -> [count, error, last text] of the lines held back in its period
        self.period = period

    def start(self):
        self._writer.start()

    def line(self, kind, error, text):
        reason = reason_of(kind, text)
        with self._lock:
            go, _ = self._budget.take(reason)
            if not go:
                held = self._left_out.get(reason)
                if held is None:
                    self._left_out[reason] = [1, error, text]
                    self._writer.put_at(self._clock() + self.period, lambda: self._sum_up(reason))
                else:
                    held[0] += 1
                    held[2] = text
        if go:
            self._writer.put(self._write, error, text)

    def _sum_up(self, reason):
        """On the writer's thread, a period after a reason's first line held back: one line for them all."""
        with self._lock:
            count, error, text = self._left_out.pop(reason)
        self._write(error, '%s (%d like it in the last %g s)' % (text, count, self.period))

    def put(self, function, *args):
        """Any other line, off the caller's thread and outside the budget."""
        self._writer.put(function, *args)

    def flush(self, timeout):
        return self._writer.flush(timeout)
