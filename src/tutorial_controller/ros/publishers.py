"""Small rospy helpers for the nodes that publish at simulation rates (the simulators, the servo server).

- ``sync_publisher(topic, msg_class, stall_guard=None)``: a synchronous publisher with TCP_NODELAY (and
  optionally a ``StallGuard``) on every connection; ``make_synchronous(publisher, stall_guard)`` turns an
  existing one (actionlib's) into such a one.
- ``take_over_clock()``: for the node that makes /clock: stop receiving its own clock, set ROS time directly.
- ``stamp(ns)``: a rospy.Time from integer nanoseconds (the simulators' exact clock).
- ``WallThrottle(period)``: at most one True per ``period`` wall seconds, for warnings in a racing sim loop.
"""
import math
import socket
import struct
import time
import warnings


class WallThrottle(object):
    """At most one call per ``period`` wall seconds (rospy's throttles count ROS time, which here races)."""

    def __init__(self, period):
        self.period, self._last = period, -math.inf

    def __call__(self):
        now = time.monotonic()
        if now - self._last >= self.period:
            self._last = now
            return True
        return False


def stamp(ns):
    import rospy
    secs, nsecs = divmod(int(ns), 1000000000)
    return rospy.Time(secs, nsecs)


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
        for conn in list(publisher_impl.connections):
            sock = getattr(conn, 'socket', None)
            if sock is not None:
                sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
                if stall_guard is not None:
                    stall_guard.apply(sock)
    except Exception:  # rospy internals; without them messages still flow, only less promptly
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
    listener.impl = publisher.impl
    return publisher


def make_synchronous(publisher, stall_guard=None):
    """Makes an existing (queued) publisher synchronous, as ``sync_publisher`` would have made it: for
    connections made from now on."""
    publisher.impl.set_queue_size(None)
    publisher.impl.add_subscriber_listener(_ConnectionTuner(stall_guard, publisher.impl))


def take_over_clock():
    """For the node that publishes /clock: it need not also receive its own clock (at rtf 10 that is
    10,000 messages a second to deserialize). Returns a function that sets this node's ROS time, or None
    when rospy's internals are not as expected (then the node receives its own clock like any other)."""
    try:
        import rospy.impl.simtime as simtime
        import rospy.rostime
        sub = getattr(simtime, '_clock_sub', None)
        if sub is not None:
            sub.unregister()
            simtime._clock_sub = None
        return rospy.rostime._set_rostime
    except Exception:
        return None


def run_simulator(node_name, param_specs, sim_class, argv=None):
    """The ``main()`` of a simulator node: init, read and validate its params (nonsense: a fatal log line
    and exit 2), build ``sim_class(cfg, use_sim_time)``, run it until shutdown, close it."""
    import sys
    import pybullet
    import rospy
    from tutorial_controller import params
    rospy.init_node(node_name, argv=argv if argv is not None else sys.argv)
    try:
        cfg = params.read_private(param_specs)
    except params.ParamError as e:
        rospy.logfatal('%s: %s', node_name, e)
        sys.exit(2)
    use_sim_time = bool(rospy.get_param('/use_sim_time', False))
    try:
        sim = sim_class(cfg, use_sim_time)
    except (ValueError, RuntimeError) as e:
        rospy.logfatal('%s: %s', node_name, e)
        sys.exit(2)
    try:
        sim.run()
    except rospy.ROSInterruptException:
        pass
    except rospy.ROSException:
        if not rospy.is_shutdown():
            raise
        # shut down mid-publish: the topic closed under the loop ("publish() to a closed topic")
    except pybullet.error as e:     # the physics server went away: the GUI window was closed, typically
        rospy.logfatal('%s: PyBullet stopped: %s', node_name, e)
        sys.exit(1)
    finally:
        sim.close()
