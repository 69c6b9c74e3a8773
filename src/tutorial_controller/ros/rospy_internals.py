"""Every private rospy/actionlib attribute the package relies on, in one loud place.

Checked against Debian 12's python3-rospy 1.15.15 and python3-actionlib 1.14.0. ``REQUIRED`` lists each
attribute with the feature that needs it; ``test/unit/test_rospy_internals.py`` asserts that the installed
rospy and actionlib still have every one, so an upgrade that drops one fails ``make unit`` in seconds.
At run time a function here either does its job or raises ``InternalsMissing`` naming the feature; the
caller logs that error once (``report_missing``) and runs on without the feature, never silently.
"""
import inspect
import re

ROSPY_CHECKED = '1.15.15'
ACTIONLIB_CHECKED = '1.14.0'

_EVERY_MESSAGE = 'every message of a topic a node on sim time also receives for its clock'

# (module, class or None, attribute, how it is found: 'attr' on the class/module, or 'source' in its
# source text for instance attributes set in __init__ or module globals set at run time, feature)
REQUIRED = [
    ('rospy.topics', 'Topic', 'impl', 'source', 'synchronous publishers (TCP_NODELAY, stall guard)'),
    ('rospy.topics', '_TopicImpl', 'connections', 'source', 'synchronous publishers (TCP_NODELAY, stall guard)'),
    ('rospy.topics', '_PublisherImpl', 'set_queue_size', 'attr', "synchronous actionlib feedback"),
    ('rospy.topics', '_PublisherImpl', 'add_subscriber_listener', 'attr', "synchronous actionlib feedback"),
    ('rospy.impl.tcpros_base', 'TCPROSTransport', 'socket', 'source', 'stall guard (per-connection socket options)'),
    ('rospy.impl.transport', 'Transport', 'stat_bytes', 'source', 'one wake-up per control step on /clock'),
    ('rospy.topics', '_SubscriberImpl', 'add_callback', 'attr', 'a sensor reading in flight is not silence'),
    ('rospy.impl.simtime', None, '_clock_sub', 'source', "a simulator's clock take-over"),
    ('rospy.rostime', None, '_set_rostime', 'attr', "a simulator's clock take-over"),
    ('actionlib.action_server', 'ActionServer', 'status_timer', 'source', 'action status across a time jump'),
    ('actionlib.action_server', 'ActionServer', 'status_frequency', 'source', 'action status across a time jump'),
    ('actionlib.action_server', 'ActionServer', 'publish_status_async', 'attr', 'action status across a time jump'),
    ('actionlib.action_server', 'ActionServer', 'last_cancel', 'source', 'goals after a time jump'),
    ('actionlib.action_server', 'ActionServer', 'publish_status', 'attr', 'status messages bounded under a goal flood'),
    ('actionlib.action_server', 'ActionServer', 'status_list_timeout', 'source',
     'status messages bounded under a goal flood'),
    ('actionlib.action_server', 'ActionServer', 'status_list', 'source', 'status messages bounded under a goal flood'),
    ('actionlib.action_server', 'ActionServer', 'status_pub', 'source', 'status messages bounded under a goal flood'),
    ('actionlib.status_tracker', 'StatusTracker', 'handle_destruction_time', 'source',
     'status messages bounded under a goal flood'),
    ('actionlib.status_tracker', 'StatusTracker', 'status', 'source', 'status messages bounded under a goal flood'),
    ('actionlib.status_tracker', 'StatusTracker', 'handle_tracker', 'source',
     'status messages bounded under a goal flood'),
    ('actionlib.action_server', 'ActionServer', 'lock', 'source', 'one lock order with the action callbacks'),
    ('actionlib.action_server', 'ActionServer', 'feedback_pub', 'source', 'synchronous actionlib feedback'),
    ('actionlib.action_server', 'ActionServer', 'result_pub', 'source', 'synchronous actionlib results'),
    ('actionlib.simple_action_server', 'SimpleActionServer', 'current_goal', 'source', 'goals after a time jump'),
    ('actionlib.simple_action_server', 'SimpleActionServer', 'next_goal', 'source', 'goals after a time jump'),
    ('actionlib.simple_action_server', 'SimpleActionServer', 'internal_goal_callback', 'attr',
     'a time jump handled before the goal that follows it'),
    ('actionlib.simple_action_server', 'SimpleActionServer', 'action_server', 'source',
     'one lock order with the action callbacks'),
    ('actionlib.simple_action_client', 'SimpleActionClient', 'action_client', 'source',
     "the dashboard's action client without feedback"),
    ('actionlib.action_client', 'ActionClient', 'feedback_sub', 'source', "the dashboard's action client without feedback"),
    ('actionlib.action_client', 'ActionClient', 'last_status_msg', 'source', "the dashboard's action client without feedback"),
    ('actionlib.action_client', 'ActionClient', 'pub_goal', 'source', "the dashboard's action client without feedback"),
    ('rospy.msg', 'AnyMsg', '_buff', 'source', 'raw reads of a topic (AnyMsg bytes)'),
    ('rospy.impl.tcpros_base', 'TCPROSTransport', 'protocol', 'source', _EVERY_MESSAGE),
    ('rospy.impl.tcpros_base', 'TCPROSTransportProtocol', 'queue_size', 'source', _EVERY_MESSAGE),
]


class InternalsMissing(RuntimeError):
    """A private attribute the package relies on is not there: the named feature is off."""

    def __init__(self, feature, error):
        RuntimeError.__init__(self, '%s is off: rospy/actionlib internals not as expected (%s; checked against '
                              'rospy %s, actionlib %s)' % (feature, error, ROSPY_CHECKED, ACTIONLIB_CHECKED))
        self.feature = feature


_reported = set()


def report_missing(error):
    """Logs ``error`` (an InternalsMissing) as one rospy error line, once per feature."""
    import rospy
    if error.feature not in _reported:
        _reported.add(error.feature)
        rospy.logerr('%s: %s', rospy.get_name(), error)


def missing_attributes():
    """The REQUIRED entries the installed rospy/actionlib lack, as (module, class, attribute, feature)."""
    import importlib
    missing = []
    for module_name, class_name, attribute, how, feature in REQUIRED:
        try:
            owner = importlib.import_module(module_name)
            if class_name:
                owner = getattr(owner, class_name)
            if how == 'attr':
                present = hasattr(owner, attribute)
            else:
                source = inspect.getsource(owner)
                present = re.search(r'\b%s\s*=' % re.escape(attribute), source) is not None
        except (ImportError, AttributeError, OSError, TypeError):
            present = False
        if not present:
            missing.append((module_name, class_name, attribute, feature))
    return missing


# --- publishers -------------------------------------------------------------------------------------
def connection_sockets(publisher_impl, feature):
    """The sockets of a publisher's connections (rospy ``_PublisherImpl.connections[i].socket``)."""
    try:
        return [conn.socket for conn in list(publisher_impl.connections) if getattr(conn, 'socket', None) is not None]
    except AttributeError as error:
        raise InternalsMissing(feature, error)


def publisher_impl(publisher, feature):
    """rospy ``Publisher.impl``: the topic's shared implementation, which holds the connections."""
    try:
        return publisher.impl
    except AttributeError as error:
        raise InternalsMissing(feature, error)


def make_queue_synchronous(publisher, listener, feature):
    """An existing queued publisher (actionlib's) writes in the caller's thread from now on, and
    ``listener`` hears of its new connections."""
    try:
        publisher.impl.set_queue_size(None)
        publisher.impl.add_subscriber_listener(listener)
    except AttributeError as error:
        raise InternalsMissing(feature, error)


# --- clock ------------------------------------------------------------------------------------------
_WAKE_FEATURE = 'one wake-up per control step on /clock'


def bytes_received(subscriber):
    """Bytes rospy's connections of ``subscriber`` have received (``TCPROSTransport.stat_bytes``)."""
    try:
        return sum(conn.stat_bytes for conn in list(subscriber.impl.connections))
    except AttributeError as error:
        raise InternalsMissing(_WAKE_FEATURE, error)


class ReaderBehind(object):
    """Whether ``subscriber``'s reader thread holds a message it has not handed to the callbacks yet:
    bytes still in the kernel's socket (``FIONREAD``), or bytes rospy has read on a connection
    (``stat_bytes``, counted right after each ``recv``) beyond those it had read when that connection's
    last message reached the callbacks. The second closes the window between rospy's ``recv`` and the
    callback, where a reader thread that lost the CPU or the GIL holds the reading while the socket is
    empty. A connection that has delivered nothing yet (its count starts with the handshake it wrote) is
    judged on its socket alone. Ask ``behind()``."""

    feature = 'a sensor reading in flight is not silence'

    def __init__(self, subscriber):
        self._subscriber = subscriber
        self._delivered = {}   # connection -> its stat_bytes when its last message reached the callbacks
        try:   # called after the callbacks registered before it, in rospy's reader thread
            subscriber.impl.add_callback(self._on_message, None)
        except AttributeError as error:
            raise InternalsMissing(self.feature, error)

    def _connections(self):
        try:
            return list(self._subscriber.impl.connections)
        except AttributeError as error:
            raise InternalsMissing(self.feature, error)

    def _on_message(self, msg, _args=None):
        header = getattr(msg, '_connection_header', None)   # the delivering connection's own header dict
        try:
            self._delivered = {conn: conn.stat_bytes if conn.header is header else self._delivered.get(conn)
                               for conn in self._connections()}
        except AttributeError as error:
            raise InternalsMissing(self.feature, error)

    def behind(self):
        delivered = self._delivered
        try:
            for conn in self._connections():
                mark = delivered.get(conn)
                if mark is not None and conn.stat_bytes > mark:
                    return True
        except AttributeError as error:
            raise InternalsMissing(self.feature, error)
        return bytes_waiting(self._subscriber) > 0


def bytes_waiting(subscriber):
    """Bytes received by the kernel on ``subscriber``'s connections that rospy has not read yet."""
    import fcntl
    import struct
    import termios
    total = 0
    for sock in connection_sockets(publisher_impl(subscriber, 'silence judged on the socket'),
                                   'silence judged on the socket'):
        try:
            total += struct.unpack('i', fcntl.ioctl(sock.fileno(), termios.FIONREAD, b'\0\0\0\0'))[0]
        except (OSError, ValueError):   # a connection closing under us
            pass
    return total


def _set_receive_options(subscriber, feature, options):
    """``options`` ((level, name, value), ...) on the sockets of ``subscriber``'s connections."""
    for sock in connection_sockets(publisher_impl(subscriber, feature), feature):
        try:
            for level, name, value in options:
                sock.setsockopt(level, name, value)
        except OSError:   # a connection closing under us; a new one starts with the defaults
            pass


def set_receive_low_water(subscriber, size):
    """``SO_RCVLOWAT`` of the sockets of ``subscriber``'s connections: the kernel wakes rospy's receive
    thread once ``size`` bytes wait, not at every message."""
    import socket
    _set_receive_options(subscriber, _WAKE_FEATURE, [(socket.SOL_SOCKET, socket.SO_RCVLOWAT, int(size))])


def set_receive_batch(subscriber, size, timeout):
    """Batched reads on ``subscriber``'s connections: the kernel wakes rospy's receive thread once
    ``size`` bytes wait (``SO_RCVLOWAT``) or ``timeout`` s after it started waiting (``SO_RCVTIMEO``), so
    that fewer bytes are not held back for long: after the timeout ``recv`` returns what is there, or
    fails with EAGAIN when nothing is, which rospy's ``recv_buff`` takes as "nothing yet" and reads again
    (``test_rospy_internals`` checks that)."""
    import socket
    import struct
    seconds = int(timeout)
    timeval = struct.pack('ll', seconds, int((timeout - seconds) * 1e6))
    _set_receive_options(subscriber, 'batched reads of a fast topic',
                         [(socket.SOL_SOCKET, socket.SO_RCVTIMEO, timeval),
                          (socket.SOL_SOCKET, socket.SO_RCVLOWAT, int(size))])


def receive_every_message(subscriber):
    """No message dropped on the connections ``subscriber`` has now: rospy fixes a connection's queue
    when it connects, from the topic's queue size then. On sim time rospy's own /clock subscriber (queue 1)
    comes first, so a later /clock subscriber's ``queue_size`` does not reach the connection it shares, and
    a reader thread that falls behind keeps only the last of the ticks it reads at once. Call it once a
    message has arrived (the connection is listed by then); a connection made later takes the topic's
    queue size, which a later subscriber's ``queue_size`` did set."""
    try:
        for conn in list(subscriber.impl.connections):
            conn.protocol.queue_size = None
    except AttributeError as error:
        raise InternalsMissing(_EVERY_MESSAGE, error)


def take_over_clock():
    """For the node that publishes /clock: stop receiving its own clock (rospy's ``simtime._clock_sub``)
    and return rospy's ``rostime._set_rostime`` to set this node's ROS time directly."""
    feature = "the simulator's clock take-over"
    try:
        import rospy.impl.simtime as simtime
        import rospy.rostime
        set_rostime = rospy.rostime._set_rostime
        sub = simtime._clock_sub
    except AttributeError as error:
        raise InternalsMissing(feature, error)
    if sub is not None:
        sub.unregister()
        simtime._clock_sub = None
    return set_rostime


# --- actionlib --------------------------------------------------------------------------------------
def action_lock(simple_server):
    """The ActionServer's lock, which actionlib holds around the goal and preempt callbacks."""
    try:
        return simple_server.action_server.lock
    except AttributeError as error:
        raise InternalsMissing('one lock order with the action callbacks', error)


def action_publisher(simple_server, kind):
    """actionlib's ``feedback`` or ``result`` publisher (queued, 50: under a goal flood results are lost)."""
    try:
        return getattr(simple_server.action_server, kind + '_pub')
    except AttributeError as error:
        raise InternalsMissing('synchronous actionlib %s' % kind, error)


def take_status_timer(simple_server):
    """Stops actionlib's status timer (a thread woken by every ROS time update, which dies on
    ROSTimeMovedBackwardsException) and returns (period s, publish) for the owner's thread to send the
    status itself; (None, None) when actionlib sends none (status_frequency 0)."""
    try:
        inner = simple_server.action_server
        if inner.status_timer is None or not inner.status_frequency > 0:
            return None, None
        inner.status_timer.shutdown()
        inner.status_timer = None
        return 1.0 / inner.status_frequency, inner.publish_status_async
    except AttributeError as error:
        raise InternalsMissing('action status across a time jump', error)


def bound_status(simple_server, status_list_timeout, coalesce):
    """actionlib publishes the whole status list at every goal transition (three per preempted goal) and
    keeps each finished goal in it for ``status_list_timeout`` (5 s by default): under 200 goals/s that is
    600 messages a second of 1000 statuses each, and its publish does rospy.Time arithmetic per entry and
    formats a debug line (a YAML dump of the goal id) per entry it removes. Here the list keeps finished
    goals ``status_list_timeout`` s (a rospy.Duration), the publish is ``lean_publish`` (same message) and
    ``coalesce(publish)`` stands for it at every transition.

    Each goal's StatusTracker and its HandleTrackerDeleter refer to each other (a port of C++'s weak
    pointer that Python holds strongly), so a dropped tracker, with its goal and a dozen other objects,
    waited for a full collection of the cyclic GC, which CPython runs rarely: after two 2000-goal floods
    4000 of them were still alive and the server's RSS grew 2 MB per flood. The publish breaks that cycle
    as it drops the tracker, so reference counting frees it at once."""
    feature = 'status messages bounded under a goal flood'
    try:
        inner = simple_server.action_server
        inner.status_list_timeout = status_list_timeout
        inner.publish_status = coalesce(_lean_publish(inner, feature))
    except AttributeError as error:
        raise InternalsMissing(feature, error)


def _lean_publish(inner, feature):
    """actionlib's ``ActionServer.publish_status``, once through the list: the statuses of the goals whose
    handles are gone for less than ``status_list_timeout`` (or still held) go out; a finished goal from
    before a jump back (its handle went "after" now) is dropped too."""
    import rospy
    from actionlib_msgs.msg import GoalStatusArray
    lock = inner.lock

    def publish():
        with lock:
            now = rospy.get_rostime()
            now_ns, keep_ns = now.to_nsec(), inner.status_list_timeout.to_nsec()
            kept = []
            try:
                status_list, status_pub = inner.status_list, inner.status_pub
                for tracker in status_list:
                    gone = tracker.handle_destruction_time
                    gone_ns = gone.secs * 1000000000 + gone.nsecs
                    if gone_ns and (gone_ns + keep_ns < now_ns or gone_ns > now_ns):
                        tracker.handle_tracker = None   # the cycle with its deleter: freed now, not at a full GC
                        continue
                    kept.append(tracker)
                status_list[:] = kept
                array = GoalStatusArray(status_list=[tracker.status for tracker in kept])
            except AttributeError as error:
                raise InternalsMissing(feature, error)
            array.header.stamp = now
            if status_pub is not None and not rospy.is_shutdown():
                status_pub.publish(array)
    return publish


def clear_goal_handles(simple_server):
    """Clears SimpleActionServer's current and next goal handles, so that goals stamped before a time
    jump no longer shadow new ones."""
    from actionlib.server_goal_handle import ServerGoalHandle
    try:
        simple_server.current_goal = ServerGoalHandle()
        simple_server.next_goal = ServerGoalHandle()
    except AttributeError as error:
        raise InternalsMissing('goals after a time jump', error)


def clamp_last_cancel(simple_server, now):
    """A cancel-all stamped after ``now`` (before a jump back to ``now``) would cancel every new goal."""
    try:
        inner = simple_server.action_server
        if inner.last_cancel > now:
            inner.last_cancel = now
    except AttributeError as error:
        raise InternalsMissing('goals after a time jump', error)


def drop_action_client_feedback(simple_client):
    """Unsubscribes a SimpleActionClient's feedback (its server may send it every control step); the
    client can then no longer ``wait_for_server``: ask ``action_server_heard`` instead."""
    try:
        simple_client.action_client.feedback_sub.unregister()
    except AttributeError as error:
        raise InternalsMissing("the dashboard's action client without feedback", error)


def action_server_heard(simple_client):
    """Whether the client has heard the server's status and the server listens to its goals."""
    try:
        inner = simple_client.action_client
        return inner.last_status_msg is not None and bool(inner.pub_goal.get_num_connections())
    except AttributeError as error:
        raise InternalsMissing("the dashboard's action client without feedback", error)


def raw_bytes(any_msg):
    """The serialized bytes a ``rospy.AnyMsg`` subscriber received."""
    try:
        return any_msg._buff
    except AttributeError as error:
        raise InternalsMissing('raw reads of a topic (AnyMsg bytes)', error)
