"""Every private rospy/actionlib attribute the transport tuning relies on, in one table.

Checked against Debian 12's python3-rospy 1.15.15 and python3-actionlib 1.14.0; ``noetic`` says whether
ros_comm's and actionlib's noetic-devel branches have the same attribute with the same meaning (read from
their sources). ``test/unit/test_tuning_internals.py`` asserts that the installed rospy and actionlib still
have every one, so an upgrade that drops one fails ``make unit`` in seconds; at run time the feature that
needs it would fall back to its plain path (``door.feature``).
"""
import collections
import inspect
import re

ROSPY_CHECKED = '1.15.15'
ACTIONLIB_CHECKED = '1.14.0'

# how: 'attr' (on the class or module) or 'source' (an instance attribute or a module global assigned in the
# source); feature: what is off without it; noetic: True/False once read in noetic-devel, None: not yet read
Internal = collections.namedtuple('Internal', 'module owner attribute how feature noetic')

_SYNC = 'synchronous publishers (TCP_NODELAY, stall guard)'
_CLOCK = 'one wake-up per control step on /clock'
_IN_FLIGHT = 'a sensor reading in flight is not silence'
_STATUS = 'status messages bounded under a goal flood'

REQUIRED = [
    Internal('rospy.topics', 'Topic', 'impl', 'source', _SYNC, None),
    Internal('rospy.topics', '_TopicImpl', 'connections', 'source', _SYNC, None),
    Internal('rospy.topics', '_PublisherImpl', 'set_queue_size', 'attr', _SYNC, None),
    Internal('rospy.topics', '_PublisherImpl', 'add_subscriber_listener', 'attr', _SYNC, None),
    Internal('rospy.impl.tcpros_base', 'TCPROSTransport', 'socket', 'source', _SYNC, None),
    Internal('rospy.impl.transport', 'Transport', 'stat_bytes', 'source', _CLOCK, None),
    Internal('rospy.impl.tcpros_base', 'TCPROSTransport', 'header', 'source', _IN_FLIGHT, None),
    Internal('rospy.topics', '_SubscriberImpl', 'add_callback', 'attr', _IN_FLIGHT, None),
    Internal('rospy.impl.simtime', None, '_clock_sub', 'source', "the simulator's clock take-over", None),
    Internal('rospy.rostime', None, '_set_rostime', 'attr', "the simulator's clock take-over", None),
    Internal('rospy.msg', 'AnyMsg', '_buff', 'source', 'raw reads of a topic (AnyMsg bytes)', None),
    Internal('actionlib.action_server', 'ActionServer', 'feedback_pub', 'source',
             'synchronous actionlib feedback and results', None),
    Internal('actionlib.action_server', 'ActionServer', 'result_pub', 'source',
             'synchronous actionlib feedback and results', None),
    Internal('actionlib.action_server', 'ActionServer', 'status_timer', 'source',
             'the control thread sends the action status', None),
    Internal('actionlib.action_server', 'ActionServer', 'status_list_timeout', 'source', _STATUS, None),
    Internal('actionlib.action_server', 'ActionServer', 'status_list', 'source', _STATUS, None),
    Internal('actionlib.action_server', 'ActionServer', 'status_pub', 'source', _STATUS, None),
    Internal('actionlib.action_server', 'ActionServer', 'lock', 'source', _STATUS, None),
    Internal('actionlib.status_tracker', 'StatusTracker', 'handle_destruction_time', 'source', _STATUS, None),
    Internal('actionlib.status_tracker', 'StatusTracker', 'status', 'source', _STATUS, None),
    Internal('actionlib.status_tracker', 'StatusTracker', 'handle_tracker', 'source', _STATUS, None),
    Internal('actionlib.action_server', 'ActionServer', 'last_cancel', 'source', 'goals after a time jump', None),
    Internal('actionlib.simple_action_client', 'SimpleActionClient', 'action_client', 'source',
             'an action client without feedback', None),
    Internal('actionlib.action_client', 'ActionClient', 'feedback_sub', 'source',
             'an action client without feedback', None),
    Internal('actionlib.action_client', 'ActionClient', 'last_status_msg', 'source',
             'an action client without feedback', None),
    Internal('actionlib.action_client', 'ActionClient', 'pub_goal', 'source', 'an action client without feedback', None),
]


def missing_attributes(required=None):
    """The entries of ``required`` (default ``REQUIRED``) the installed rospy/actionlib lack."""
    import importlib
    missing = []
    for entry in REQUIRED if required is None else required:
        try:
            owner = importlib.import_module(entry.module)
            if entry.owner:
                owner = getattr(owner, entry.owner)
            if entry.how == 'attr':
                present = hasattr(owner, entry.attribute)
            else:
                present = re.search(r'\b%s\s*=' % re.escape(entry.attribute), inspect.getsource(owner)) is not None
        except (ImportError, AttributeError, OSError, TypeError):
            present = False
        if not present:
            missing.append(entry)
    return missing
