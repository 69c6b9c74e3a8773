"""A page of the dashboard as its web server sees it (pure, no rospy): what the page shows and what it
may send. The web server (``node.Dashboard``) knows a side only through this interface; the servo side
(``servo_page``) and the AIR-2 side (``air2_page``) build it from the ``panels`` and their ROS links.

A side has
- ``page``: the file in the package's web/ its page is served from;
- ``config``: what a page is told when it connects (its title, the server's limits, ...);
- ``start()`` / ``stop()``: the subscriptions held only while a page is open (the fast topics), taken
  when the first page connects and dropped when the last one goes;
- ``opening()``: the messages a page gets when it connects: hello, the samples drawn so far, each
  panel's state;
- ``frame(count)``: the messages every open page gets at frame ``count`` (``FRAME_RATE_HZ``): new
  samples (a reset first when ROS time jumped back), then what each panel has to say;
- ``requests``: op -> ``Request``, everything a page may ask; the server refuses any other op.
"""
import collections

RESTART_TEXT = 'ROS time jumped back (simulator restarted)'


class Subscription(collections.namedtuple('Subscription', 'topic msg_class callback queue_size tcp_nodelay',
                                          defaults=(True,))):
    """A topic held while a page is open: ``callback(msg)`` hands the message to a model."""
    __slots__ = ()


class Request(collections.namedtuple('Request', 'handler limit blocking', defaults=(None, False))):
    """One thing a page may ask. ``handler(message)`` returns the reply's text, or raises
    ``validation.InputError`` with the reason it sent nothing. ``limit``: what the rate limit calls it
    (None: never limited, so that a cancel always gets through). ``blocking``: the handler waits on
    another process (a service call), so it runs off the web server's loop."""
    __slots__ = ()


class RobotPage(object):
    """What one page shows and may send. ``samples``: the ``frames.FrameBuffer`` of its plot;
    ``panels``: its other content (``panels.Panel``); ``held``: what ``start``/``stop`` take and drop
    (an object with ``start()`` and ``stop()``, or None)."""
    page = None

    def __init__(self, config, samples, panels, requests, held=None):
        self.config = dict(config)
        self.samples = samples
        self.panels = list(panels)
        self.requests = dict(requests)
        self.held = held

    def start(self):
        if self.held is not None:
            self.held.start()

    def stop(self):
        if self.held is not None:
            self.held.stop()

    def opening(self):
        messages = [dict(self.config, type='hello'),
                    dict(self.samples.columns(self.samples.snapshot()), type='history')]
        for panel in self.panels:
            messages.extend(panel.opening())
        return messages

    def before_frame(self, count):
        """Work due on the web server's loop before each frame (none here)."""

    def frame(self, count):
        self.before_frame(count)
        messages = []
        samples, restarted = self.samples.take()
        if restarted:
            messages.append({'type': 'reset', 'why': RESTART_TEXT})
        if samples:
            messages.append(dict(self.samples.columns(samples), type='samples'))
        for panel in self.panels:
            messages.extend(panel.frame(count, restarted))
        return messages
