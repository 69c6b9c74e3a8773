"""Every private rospy/actionlib attribute the package relies on, in one loud place.

Checked against Debian 12's python3-rospy 1.15.15 and python3-actionlib 1.14.0. ``REQUIRED`` lists each
attribute with the feature that needs it; ``test/unit/test_rospy_internals.py`` asserts that the installed
rospy and actionlib still have every one, so an upgrade that drops one fails ``make unit`` in seconds.
At run time a function here either does its job or raises ``InternalsMissing`` naming the feature; the
caller logs that error once (``report_missing``) and runs on without the feature, never silently.
"""
import inspect

ROSPY_CHECKED = '1.15.15'
ACTIONLIB_CHECKED = '1.14.0'

# (module, class or None, attribute, how it is found: 'attr' on the class/module, or 'source' in its
# source text for instance attributes set in __init__ or module globals set at run time, feature)
REQUIRED = [
    ('rospy.topics', 'Topic', 'impl', 'source', 'synchronous publishers (TCP_NODELAY, stall guard)'),
    ('rospy.topics', '_TopicImpl', 'connections', 'source', 'synchronous publishers (TCP_NODELAY, stall guard)'),
    ('rospy.topics', '_PublisherImpl', 'set_queue_size', 'attr', "synchronous actionlib feedback"),
    ('rospy.topics', '_PublisherImpl', 'add_subscriber_listener', 'attr', "synchronous actionlib feedback"),
    ('rospy.impl.tcpros_base', 'TCPROSTransport', 'socket', 'source', 'stall guard (per-connection socket options)'),
    ('rospy.impl.simtime', None, '_clock_sub', 'source', "a simulator's clock take-over"),
    ('rospy.rostime', None, '_set_rostime', 'attr', "a simulator's clock take-over"),
    ('actionlib.action_server', 'ActionServer', 'status_timer', 'source', 'action status across a time jump'),
    ('actionlib.action_server', 'ActionServer', 'status_frequency', 'source', 'action status across a time jump'),
    ('actionlib.action_server', 'ActionServer', 'publish_status_async', 'attr', 'action status across a time jump'),
    ('actionlib.action_server', 'ActionServer', 'last_cancel', 'source', 'goals after a time jump'),
    ('actionlib.action_server', 'ActionServer', 'lock', 'source', 'one lock order with the action callbacks'),
    ('actionlib.action_server', 'ActionServer', 'feedback_pub', 'source', 'synchronous actionlib feedback'),
    ('actionlib.simple_action_server', 'SimpleActionServer', 'current_goal', 'source', 'goals after a time jump'),
    ('actionlib.simple_action_server', 'SimpleActionServer', 'next_goal', 'source', 'goals after a time jump'),
    ('actionlib.simple_action_server', 'SimpleActionServer', 'internal_goal_callback', 'attr',
     'time-jump detection on goal arrival'),
    ('actionlib.simple_action_server', 'SimpleActionServer', 'action_server', 'source',
     'one lock order with the action callbacks'),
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
                present = ('self.%s =' % attribute in source) or ('%s =' % attribute in source)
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


def feedback_publisher(simple_server):
    try:
        return simple_server.action_server.feedback_pub
    except AttributeError as error:
        raise InternalsMissing('synchronous actionlib feedback', error)


def replace_status_timer(simple_server):
    """actionlib's status timer dies on ROSTimeMovedBackwardsException; this one resets instead."""
    import rospy
    try:
        inner = simple_server.action_server
        if inner.status_timer is None:
            return
        inner.status_timer.shutdown()
        inner.status_timer = rospy.Timer(rospy.Duration(1.0 / inner.status_frequency),
                                         inner.publish_status_async, reset=True)
    except AttributeError as error:
        raise InternalsMissing('action status across a time jump', error)


def current_goal_stamp(simple_server):
    """The stamp of the goal SimpleActionServer holds as current, or None when it holds none."""
    try:
        current = simple_server.current_goal
    except AttributeError as error:
        raise InternalsMissing('time-jump detection on goal arrival', error)
    return current.get_goal_id().stamp if current.get_goal() else None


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
