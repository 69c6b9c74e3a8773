"""Decimation of a fast topic to what a browser draws smoothly (pure, no rospy).

ROS callbacks ``add`` samples; the web server ``take``s them once a frame (``FRAME_RATE_HZ``, about 30 a
second however fast the topic runs) and sends at most ``points_per_frame`` of them, evenly spread with the
newest kept. What was sent stays in a bounded ``history`` so that a tab opened later draws the window at once.
A sample older than the one before (ROS time jumped back: a simulator restart) starts the record afresh.
"""
import collections
import threading

FRAME_RATE_HZ = 30.0
POINTS_PER_FRAME = 4        # 120 points a second: 100 Hz comes through whole, 1 kHz thinned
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
