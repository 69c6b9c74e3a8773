"""The content of a dashboard page besides its plot (pure, no rospy): each panel turns one model into
the JSON messages its page draws, what a page gets when it connects (``opening``) and what is new at a
frame (``frame(count, restarted)``; ``restarted``: ROS time jumped back since the last frame). The
models are fed from ROS callbacks on other threads; a panel reads them on the web server's loop.
"""
import threading

from tutorial_controller.dashboard.frames import FRAME_RATE_HZ
from tutorial_controller.dashboard.model import json_figures

EVERY_SECOND = int(FRAME_RATE_HZ)   # frames
METRICS_EVERY = EVERY_SECOND        # frames between two step-metric updates (a few ms each)


class Panel(object):
    def opening(self):
        return []

    def frame(self, count, restarted):
        return []


class Goals(Panel):
    """The goal log (``model.GoalLog``) and whether the server is up (``server_up()``): sent when
    ``changed`` (a ``threading.Event`` its feeders set) and once a second, so that a server going
    silent shows."""

    def __init__(self, log, changed, server_up):
        self.log, self.changed, self.server_up = log, changed, server_up

    def message(self):
        return {'type': 'goals', 'goals': self.log.snapshot(), 'server_up': self.server_up()}

    def opening(self):
        return [self.message()]

    def frame(self, count, restarted):
        if self.changed.is_set() or count % EVERY_SECOND == 0:
            self.changed.clear()
            return [self.message()]
        return []


class Gains(Panel):
    """A controller's gains: ``source.reported`` (what the server says it runs), ``source.ranges``
    (name -> (min, max)); sent when ``source.changed`` (a ``threading.Event``) is set."""

    def __init__(self, source):
        self.source = source

    def message(self):
        return {'type': 'gains', 'reported': self.source.reported, 'ranges': self.source.ranges}

    def opening(self):
        return [self.message()]

    def frame(self, count, restarted):
        if self.source.changed.is_set():
            self.source.changed.clear()
            return [self.message()]
        return []


class StepFigures(Panel):
    """The step metrics of the servo's current step (``model.StepRecord``), every ``every`` frames
    while samples come."""

    def __init__(self, record, every=METRICS_EVERY):
        self.record, self.every = record, every
        self._version = None   # of the record when its figures were last sent

    def frame(self, count, restarted):
        if count % self.every or self.record.version == self._version:
            return []
        self._version = self.record.version
        return [{'type': 'metrics', 'figures': json_figures(self.record.figures())}]


class Path(Panel):
    """AIR-2's path on the unrolled tank (``model.UnrolledPath``): whole to a page that connects, then
    the new points; a jump back of ROS time starts it afresh."""

    def __init__(self, path):
        self.path = path

    def opening(self):
        return [{'type': 'path', 'points': self.path.snapshot(), 'reset': True}]

    def frame(self, count, restarted):
        if restarted:
            self.path.clear()
        points = self.path.take()
        if points or restarted:
            return [{'type': 'path', 'points': points, 'reset': restarted}]
        return []


class Latest(object):
    """The newest of a fast stream (put from a ROS callback), taken at most once."""

    def __init__(self):
        self._lock = threading.Lock()
        self._value = None

    def put(self, value):
        with self._lock:
            self._value = value

    def take(self):
        with self._lock:
            value, self._value = self._value, None
            return value


class Feedback(Panel):
    """The newest action feedback (a dict in a ``Latest``), sent once."""

    def __init__(self, latest):
        self.latest = latest

    def frame(self, count, restarted):
        feedback = self.latest.take()
        return [dict(feedback, type='feedback')] if feedback else []
