"""Log lines off the control path: a budget per kind of line, and a thread that writes them.

A log line takes milliseconds (rosout's serialization, the log file), and a terminal that stops reading
(Ctrl-S, a paused or slow remote terminal) holds the thread that writes it until it reads again. So a
loop or a middleware callback hands its lines to ``LineWriter``, a thread that writes them (the control
server's goal ends, the action client's lines, the servo simulator's warnings). ``LogLines(name, write)`` keeps
at most one line per ``period`` wall s for each kind (``LogBudget``; the count of those left out goes into
the next) and hands them to its ``LineWriter``, which calls ``write(error, text)``; at most ``most`` wait,
the rest are counted in ``dropped``. No middleware here: the adapter supplies ``write``.
"""
import collections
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


class LineWriter(object):
    """Calls queued with ``put(function, *args)`` run in order in a thread of its own (``start()``);
    ``flush(timeout)`` waits (wall s) until every one ran and says whether they all did."""

    def __init__(self, name, most=1000):
        self._name, self._most = name, most
        self._cond = threading.Condition()
        self._lines = collections.deque()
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

    def _run(self):
        while True:
            with self._cond:
                while not self._lines:
                    self._cond.wait()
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
    """Goal-end lines under a budget, written off the caller's thread by ``write(error, text)``."""

    def __init__(self, name, write, period=LOG_PERIOD_S):
        self._budget = LogBudget(period)
        self._lock = threading.Lock()   # ``line`` may come from more than one thread (a leaf lock)
        self._writer = LineWriter(name)
        self._write = write
        self.period = period

    def start(self):
        self._writer.start()

    def line(self, kind, error, text):
        with self._lock:
            go, left_out = self._budget.take(kind)
        if go:
            more = ' (and %d more like it in the last %g s)' % (left_out, self.period) if left_out else ''
            self._writer.put(self._write, error, text + more)

    def put(self, function, *args):
        """Any other line, off the caller's thread and outside the budget."""
        self._writer.put(function, *args)

    def flush(self, timeout):
        return self._writer.flush(timeout)
