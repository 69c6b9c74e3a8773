"""Publishers for the nodes that publish at control and simulation rates.

- ``publisher(tuning, topic, msg_class, stall_guard)``: tuned, a synchronous publisher with TCP_NODELAY and
  the ``StallGuard`` on every connection; plain, a queued rospy publisher (its writer threads never block the
  caller; it costs CPU and a thread hand-over per message). ``make_synchronous(tuning, publisher,
  stall_guard)`` turns an existing queued one (actionlib's feedback and result) into a tuned one.
- A guarded publisher that drops a connection asks the dropped subscriber to connect again
  (``Reconnector``): rospy subscribers do not do it by themselves.
"""
import socket
import struct
import threading
import warnings
import xmlrpc.client

import rosgraph
import rospy

from tutorial_controller.ros1.tuning.switch import feature


SYNC = 'sync-publishers'
PLAIN_QUEUE_SIZE = 10   # messages a plain publisher's writer thread may hold per connection


class StallGuard(object):
    """What keeps a synchronous publisher's caller from blocking on a subscriber that stopped reading.

    A synchronous publish writes in the caller's thread: a subscriber that stops reading (a suspended
    ``rostopic echo``, a node across a cut link) fills its socket and then blocks the caller. With a guard,
    each connection gets a kernel send timeout (SO_SNDTIMEO: no poll() before every send), or with
    ``send_timeout`` 0 it is non-blocking, so the write fails and rospy drops that one connection; and a
    bounded send buffer (SO_SNDBUF: Linux would otherwise grow it to 4 MB, minutes of a controller's
    messages), so a stalled subscriber is found in seconds. It only bites on a full socket: the
    subscriber's own receive buffer (128 kB and up) plus ``send_buffer`` of backlog. A partly written
    message is no harm: rospy closes that connection.
    """

    def __init__(self, send_timeout, send_buffer):
        self.send_timeout, self.send_buffer = float(send_timeout), int(send_buffer)

    def apply(self, sock):
        if self.send_timeout > 0:
            seconds, micros = int(self.send_timeout), int(round((self.send_timeout % 1) * 1e6))
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_SNDTIMEO, struct.pack('ll', seconds, micros))
        else:
            sock.setblocking(False)
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, self.send_buffer)


# The controllers publish under their action lock, so they use this guard: 50 ms once per stalled
# connection, and a 64 kB buffer (seconds of /control/error plus feedback at 100 Hz).
CONTROLLER_STALL_GUARD = StallGuard(send_timeout=0.05, send_buffer=65536)
# The simulators must not wait at all (the physics, the clock and every other subscriber would wait with
# them): non-blocking writes. The buffer is the backlog a live but descheduled subscriber may have before
# it is dropped: 256 kB asked (Linux doubles it) is seconds of /clock at 1 kHz even at 5x real time.
SIMULATOR_STALL_GUARD = StallGuard(send_timeout=0.0, send_buffer=262144)


def connection_sockets(publisher_impl):
    """The sockets of a publisher's (or subscriber's) connections (rospy ``_TopicImpl.connections[i].socket``)."""
    return [conn.socket for conn in list(publisher_impl.connections) if getattr(conn, 'socket', None) is not None]


@feature(SYNC)
def _tune_connections(tuner):
    """TCP_NODELAY (rospy sets it only when the subscriber asks, and rospy's own /clock subscriber does
    not: Nagle would then batch the clock), and the stall guard, on every connection of the publisher."""
    try:
        for sock in connection_sockets(tuner.impl):
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            if tuner.stall_guard is not None:
                tuner.stall_guard.apply(sock)
    except OSError:   # the connection closed meanwhile: rospy drops it
        pass


class Reconnector(object):
    """Brings back the subscribers a guarded publisher dropped.

    rospy's subscriber connects to a publisher only when the master tells it of one (publisherUpdate at
    registration); a connection its publisher closes stays closed (test/rostest/rospy_reconnect.test shows
    it on rospy 1.15.15). So after a drop this asks each subscriber the master lists for the topic, but
    that this node no longer serves, to connect again: the slave API's publisherUpdate with the topic's
    full publisher list, as the master would send it, called from here with a timeout (the master's few
    notification threads would hang on a node across a cut link). A subscriber still holding its end of
    the old connection ignores it until it has seen that connection close, so this retries on the wall
    clock (ROS time may be what stopped), 0.5 s after the drop, then every 1, 2, 4, 5, 5 ... s while any
    is missing: a subscriber that stays unreachable costs one master query per 5 s.
    """
    FIRST_RETRY, MAX_RETRY, CALL_TIMEOUT = 0.5, 5.0, 2.0

    def __init__(self, topic):
        self.topic = topic
        self.reconnected = 0      # publisherUpdate calls a subscriber answered
        self._dropped = threading.Event()
        self._thread = None

    def dropped(self):
        """A connection went (called by rospy in the publishing thread: only a flag here)."""
        self._dropped.set()
        if self._thread is None:
            self._thread = threading.Thread(target=self._run, name='reconnect %s' % self.topic, daemon=True)
            self._thread.start()

    def _run(self):
        while not rospy.is_shutdown():
            if not self._dropped.wait(1.0):
                continue
            self._dropped.clear()
            delay = self.FIRST_RETRY
            while not rospy.is_shutdown():
                if self._dropped.wait(delay):       # another drop meanwhile: start over
                    self._dropped.clear()
                    delay = self.FIRST_RETRY
                    continue
                try:
                    if not self.reconnect_missing():
                        break
                except (OSError, xmlrpc.client.Error, RuntimeError) as error:   # the master is away
                    rospy.logdebug('%s: reconnecting %s: %s', rospy.get_name(), self.topic, error)
                delay = min(2 * delay, self.MAX_RETRY)

    def reconnect_missing(self):
        """Sends publisherUpdate to each missing subscriber; returns how many were missing."""
        me = rospy.get_name()
        master = rosgraph.Master(me)
        publishers, subscribers, _ = master.getSystemState()
        registered = set(dict(subscribers).get(self.topic, []))
        code, _, bus = _proxy(rospy.get_node_uri(), self.CALL_TIMEOUT).getBusInfo(me)
        served = {c[1] for c in bus if c[2] == 'o' and c[4] == self.topic and c[5]} if code == 1 else set()
        missing = sorted(registered - served)
        if missing:
            uris = [master.lookupNode(node) for node in dict(publishers).get(self.topic, [])]
            for node in missing:
                try:
                    code, _, _ = _proxy(master.lookupNode(node), self.CALL_TIMEOUT).publisherUpdate(
                        me, self.topic, uris)
                    self.reconnected += code == 1
                except (OSError, xmlrpc.client.Error, rosgraph.MasterError):
                    pass     # unreachable (a cut link, a dead node): the next round asks again
        return len(missing)


class _TimeoutTransport(xmlrpc.client.Transport):
    def __init__(self, timeout):
        xmlrpc.client.Transport.__init__(self)
        self.timeout = timeout

    def make_connection(self, host):
        connection = xmlrpc.client.Transport.make_connection(self, host)
        connection.timeout = self.timeout
        return connection


def _proxy(uri, timeout):
    return xmlrpc.client.ServerProxy(uri, transport=_TimeoutTransport(timeout))


class _ConnectionTuner(object):
    """Tunes each new connection of a publisher (see ``_tune_connections``); with a stall guard it also
    brings back dropped subscribers (``Reconnector``)."""

    def __init__(self, tuning, stall_guard, publisher_impl=None, topic=None):
        self.tuning, self.stall_guard, self.impl = tuning, stall_guard, publisher_impl
        self.reconnector = Reconnector(topic) if stall_guard is not None and topic else None

    def peer_subscribe(self, topic_name, topic_publish, peer_publish):
        if self.impl is not None:
            _tune_connections(self)

    def peer_unsubscribe(self, topic_name, num_peers):
        if self.reconnector is not None:
            self.reconnector.dropped()


def _queued(tuning, topic, msg_class, stall_guard=None, reconnect=True):
    return rospy.Publisher(topic, msg_class, queue_size=PLAIN_QUEUE_SIZE)


@feature(SYNC, fallback=_queued)
def publisher(tuning, topic, msg_class, stall_guard=None, reconnect=True):
    """Tuned: a synchronous publisher with TCP_NODELAY on each connection; with a ``stall_guard`` (and
    ``reconnect``) a dropped subscriber is asked to connect again (``Reconnector``). Plain: a queued one.

    Synchronous (no ``queue_size``): rospy's queued publishers hand every message to a writer thread per
    connection and yield the GIL after each one; at 1000 clock messages per simulated second that costs
    the loop several times the CPU of writing to the sockets directly (docs/benchmarks.md). The messages are
    small and rospy subscribers drain their sockets continuously, so a write does not block; for the one
    that stops reading, the ``stall_guard``.
    """
    listener = _ConnectionTuner(tuning, stall_guard, topic=rospy.names.resolve_name(topic) if reconnect else None)
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', SyntaxWarning)      # rospy's nudge towards queue_size
        sync = rospy.Publisher(topic, msg_class, subscriber_listener=listener)
    listener.impl = sync.impl
    return sync


@feature(SYNC)
def make_synchronous(tuning, queued, stall_guard=None):
    """An existing queued publisher (actionlib's) writes in the caller's thread from now on, with the
    tuning of ``publisher`` on the connections made from now on."""
    tuner = _ConnectionTuner(tuning, stall_guard, queued.impl, queued.resolved_name)
    queued.impl.set_queue_size(None)
    queued.impl.add_subscriber_listener(tuner)
