"""Decimation of a fast topic to what a browser draws smoothly (pure, no rospy).

ROS callbacks ``add`` samples; the web server ``take``s them once a frame (``FRAME_RATE_HZ``, about 30 a
second however fast the topic runs) and sends at most ``points_per_frame`` of them, evenly spread with the
newest kept. What was sent stays in a bounded ``history`` so that a tab opened later draws the window at once.
A sample older than the one before (ROS time jumped back: a simulator restart) starts the record afresh.
"""
import collections
import threading

FRAME_RATE_HZ = 30.0
POINTS_PER_FRAME = 8        # 240 points a second: 100 Hz comes through whole (also read in batches of
                            # 4, two of which may fall in one frame), 1 kHz thinned
PENDING_MAX = 10000         # samples kept between two frames if the web server falls behind


def decimate(samples, count):
    """At most ``count`` of ``samples``, evenly spaced, first and last included."""
    if len(samples) <= count:
        return list(samples)
    if count <= 1:
        return list(samples[-1:])
    last = len(samples) - 1
    return [samples[round(i * last / (count - 1))] for i in range(count)]


class FrameBuffer(object):
    """Samples (tuples ``(t, value, ...)``, one value per field) between two frames, and what was sent."""

    def __init__(self, fields, points_per_frame=POINTS_PER_FRAME, history=4000):
        self.fields = tuple(fields)
        self.points_per_frame = points_per_frame
        self._lock = threading.Lock()
        self._pending = collections.deque(maxlen=PENDING_MAX)
        self.history = collections.deque(maxlen=history)
        self._last_t = None
        self._restarted = False

    def add(self, sample):
        with self._lock:
            if self._last_t is not None and sample[0] < self._last_t:
                self._pending.clear()
                self._restarted = True
            self._last_t = sample[0]
            self._pending.append(sample)

    def take(self):
        """(the frame's samples, whether time jumped back since the last frame); the samples join the
        history (which a jump empties first)."""
        with self._lock:
            pending, self._pending = list(self._pending), collections.deque(maxlen=PENDING_MAX)
            restarted, self._restarted = self._restarted, False
            if restarted:
                self.history.clear()
            frame = decimate(pending, self.points_per_frame)
            self.history.extend(frame)
        return frame, restarted

    def snapshot(self):
        with self._lock:
            return list(self.history)

    def columns(self, samples):
        """``{'t': [...], field: [...]}`` of samples, the form the page's charts take."""
        names = ('t',) + self.fields
        return {name: [sample[k] for sample in samples] for k, name in enumerate(names)}


class BatchTimes(object):
    """Times for the samples of a topic read in batches, one sample per publisher step, none stamped.

    The node has the kernel wake its reader only once several messages wait (``SO_RCVLOWAT``; see
    ``ros1.tuning.readers.receive_batch``), and rospy then hands them over one after the other within
    microseconds. Their arrival time is that of the batch, so the batch's samples are labelled back from
    it at the publisher's ``period``: the last at the arrival, each earlier one a period before the next
    (exact while the publisher keeps its rate; a sample that waited for the read timeout is labelled up to
    that timeout late). Labels never go back past the previous batch's: a batch that does not fit after
    it is spread evenly over the time since. An arrival before the previous batch (ROS time jumped back)
    starts afresh.

    ``add(arrival, values, wall)`` from the reader thread returns the samples ``(t,) + values`` of the
    batch it closed (the one before, if ``values`` starts a new one); ``flush(wall)`` from the web
    server's loop closes a batch that nothing joined for ``gap`` wall s.
    """

    def __init__(self, period, gap=0.002):
        if not period > 0:
            raise ValueError('period must be positive')
        self.period, self.gap = float(period), float(gap)
        self._lock = threading.Lock()
        self._open = []            # values of the batch being read
        self._arrival = None       # its arrival (ROS time, s)
        self._wall = None          # wall time of its last sample
        self._last_t = None        # label of the last sample handed out

    def add(self, arrival, values, wall):
        with self._lock:
            closed = []
            if self._open and (wall - self._wall > self.gap or arrival < self._arrival):
                closed = self._close()
            if not self._open:
                self._arrival = arrival
            self._open.append(tuple(values))
            self._wall = wall
            return closed

    def flush(self, wall):
        with self._lock:
            if self._open and wall - self._wall > self.gap:
                return self._close()
            return []

    def _close(self):
        batch, arrival, self._open = self._open, self._arrival, []
        n = len(batch)
        times = [arrival - (n - 1 - i) * self.period for i in range(n)]
        last = self._last_t
        if last is not None and last <= arrival and times[0] <= last:
            step = (arrival - last) / n
            times = [last + (i + 1) * step for i in range(n)]
        self._last_t = arrival
        return [(t,) + values for t, values in zip(times, batch)]
