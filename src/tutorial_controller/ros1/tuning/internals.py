"""Every private rospy/actionlib attribute the transport tuning relies on, in one table.

Checked against Debian 12's python3-rospy 1.15.15 and python3-actionlib 1.14.0; ``noetic`` says whether
ros_comm's and actionlib's noetic-devel branches have the same attribute with the same meaning (read from
their sources: ros_comm 845f74602, rospy 1.16.0 and later; actionlib 3558eb3, 1.14.1; every entry is also
in the first Noetic releases, rospy 1.15.0 and actionlib 1.13.0). One difference in behaviour: before rospy
1.15.12 ``recv_buff`` did not take EAGAIN as "nothing yet", so the dashboard's batched reads
(``readers.receive_batch``) need 1.15.12 or later. ``test/unit/test_tuning_internals.py`` asserts that the
installed rospy and actionlib still have every one, so an upgrade that drops one fails ``make unit`` in seconds; at run time the feature that
needs it would fall back to its plain path (``switch.feature``).
"""
import collections
import importlib
import inspect
import re


ROSPY_CHECKED = '1.15.15'
ACTIONLIB_CHECKED = '1.14.0'

# how: 'attr' (on the class or module) or 'source' (an instance attribute or a module global assigned in the
# source); feature: what is off without it (``switch.FEATURES``); noetic: True/False once read in noetic-devel, None: not yet read
Internal = collections.namedtuple('Internal', 'module owner attribute how feature noetic')


REQUIRED = [
    Internal('rospy.topics', 'Topic', 'impl', 'source', 'sync-publishers', True),
    Internal('rospy.topics', '_TopicImpl', 'connections', 'source', 'sync-publishers', True),
    Internal('rospy.topics', '_PublisherImpl', 'set_queue_size', 'attr', 'sync-publishers', True),
    Internal('rospy.topics', '_PublisherImpl', 'add_subscriber_listener', 'attr', 'sync-publishers', True),
    Internal('rospy.impl.tcpros_base', 'TCPROSTransport', 'socket', 'source', 'sync-publishers', True),
    Internal('rospy.impl.transport', 'Transport', 'stat_bytes', 'source', 'clock-batching', True),
    Internal('rospy.impl.simtime', None, '_clock_sub', 'source', 'clock-take-over', True),
    Internal('rospy.rostime', None, '_set_rostime', 'attr', 'clock-take-over', True),
    Internal('rospy.msg', 'AnyMsg', '_buff', 'source', 'raw-reads', True),
    Internal('actionlib.action_server', 'ActionServer', 'feedback_pub', 'source',
             'sync-results', True),
    Internal('actionlib.action_server', 'ActionServer', 'result_pub', 'source',
             'sync-results', True),
    Internal('actionlib.action_server', 'ActionServer', 'status_timer', 'source',
             'status-timer', True),
    Internal('actionlib.action_server', 'ActionServer', 'status_list_timeout', 'source', 'status-list', True),
    Internal('actionlib.action_server', 'ActionServer', 'status_list', 'source', 'status-list', True),
    Internal('actionlib.action_server', 'ActionServer', 'status_pub', 'source', 'status-list', True),
    Internal('actionlib.action_server', 'ActionServer', 'lock', 'source', 'status-list', True),
    Internal('actionlib.status_tracker', 'StatusTracker', 'handle_destruction_time', 'source', 'status-list', True),
    Internal('actionlib.status_tracker', 'StatusTracker', 'status', 'source', 'status-list', True),
    Internal('actionlib.status_tracker', 'StatusTracker', 'handle_tracker', 'source', 'status-list', True),
    Internal('actionlib.action_server', 'ActionServer', 'last_cancel', 'source', 'last-cancel', True),
    Internal('actionlib.simple_action_client', 'SimpleActionClient', 'action_client', 'source',
             'client-feedback', True),
    Internal('actionlib.action_client', 'ActionClient', 'feedback_sub', 'source',
             'client-feedback', True),
]


def missing_attributes(required=None):
    """The entries of ``required`` (default ``REQUIRED``) the installed rospy/actionlib lack."""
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
