"""Synchronous publishers for the nodes that publish at control and simulation rates.

- ``sync_publisher(topic, msg_class, stall_guard=None)``: a synchronous publisher with TCP_NODELAY (and
  optionally a ``StallGuard``) on every connection; ``make_synchronous(publisher, stall_guard)`` turns an
  existing one (actionlib's feedback) into such a one.

The connection tuning reaches into rospy (``rospy_internals``); where that is not possible the node logs
one error naming the feature that is off, and messages still flow, only less promptly and unguarded.
"""
import socket
import struct
import warnings

from tutorial_controller.ros import rospy_internals

TUNING = 'synchronous publishers (TCP_NODELAY, stall guard)'


class StallGuard(object):
    """What keeps a synchronous publisher's caller from blocking on a subscriber that stopped reading.

    A synchronous publish writes in the caller's thread: a subscriber that stops reading (a suspended
    ``rostopic echo``) fills its socket and then blocks the caller. With a guard, each connection gets a
    kernel send timeout (SO_SNDTIMEO: no poll() before every send), so the write fails and rospy drops
    that one connection; and a bounded send buffer (SO_SNDBUF: Linux would otherwise grow it to 4 MB,
    minutes of a controller's messages), so a stalled subscriber is found in seconds. It only bites on a
    full socket: the subscriber's own receive buffer (128 kB and up) plus ``send_buffer`` of backlog.
    """

    def __init__(self, send_timeout, send_buffer):
        self.send_timeout, self.send_buffer = float(send_timeout), int(send_buffer)

    def apply(self, sock):
        seconds, micros = int(self.send_timeout), int(round((self.send_timeout % 1) * 1e6))
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_SNDTIMEO, struct.pack('ll', seconds, micros))
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, self.send_buffer)


# The controllers publish under their action lock, so they use this guard: 50 ms once per stalled
# connection, and a 64 kB buffer (seconds of /control/error plus feedback at 100 Hz). The simulators use
# none: for /clock, blocking is the right back-pressure (rospy does not reconnect a dropped subscriber,
# whose clock would stop for good).
CONTROLLER_STALL_GUARD = StallGuard(send_timeout=0.05, send_buffer=65536)


def _tune_connections(publisher_impl, stall_guard):
    """TCP_NODELAY (rospy sets it only when the subscriber asks, and rospy's own /clock subscriber does
    not: Nagle would then batch the clock), and the stall guard, on every connection of the publisher."""
    try:
        for sock in rospy_internals.connection_sockets(publisher_impl, TUNING):
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            if stall_guard is not None:
                stall_guard.apply(sock)
    except rospy_internals.InternalsMissing as error:
        rospy_internals.report_missing(error)
    except OSError:   # the connection closed meanwhile: rospy drops it
        pass


class _ConnectionTuner(object):
    """Tunes each new connection of a publisher (see ``_tune_connections``)."""

    def __init__(self, stall_guard, publisher_impl=None):
        self.stall_guard, self.impl = stall_guard, publisher_impl

    def peer_subscribe(self, topic_name, topic_publish, peer_publish):
        if self.impl is not None:
            _tune_connections(self.impl, self.stall_guard)

    def peer_unsubscribe(self, topic_name, num_peers):
        pass


def sync_publisher(topic, msg_class, stall_guard=None):
    """A synchronous publisher with TCP_NODELAY on each connection.

    Synchronous (no ``queue_size``): rospy's queued publishers hand every message to a writer thread per
    connection and yield the GIL after each one; at 1000 clock messages per simulated second that costs
    the loop five times the CPU of writing to the sockets directly (measured as fast as possible with one
    100 Hz controller listening: 0.093 against 0.018 CPU s per simulated s, 5x against 32x real time). The
    messages are small and rospy subscribers drain their sockets continuously, so a write does not block.
    """
    import rospy
    listener = _ConnectionTuner(stall_guard)
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', SyntaxWarning)      # rospy's nudge towards queue_size
        publisher = rospy.Publisher(topic, msg_class, subscriber_listener=listener)
    try:
        listener.impl = rospy_internals.publisher_impl(publisher, TUNING)
    except rospy_internals.InternalsMissing as error:
        rospy_internals.report_missing(error)
    return publisher


def make_synchronous(publisher, stall_guard=None):
    """Makes an existing (queued) publisher synchronous, as ``sync_publisher`` would have made it: for
    connections made from now on."""
    try:
        impl = rospy_internals.publisher_impl(publisher, 'synchronous actionlib feedback')
        rospy_internals.make_queue_synchronous(publisher, _ConnectionTuner(stall_guard, impl),
                                               'synchronous actionlib feedback')
    except rospy_internals.InternalsMissing as error:
        rospy_internals.report_missing(error)
