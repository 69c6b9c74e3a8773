"""actionlib, tuned: its server's publishers, status list and status timer; its client's feedback.

Server (``actionlib.ActionServer``, after ``start()``):

- ``synchronous_results(tuning, server, stall_guard)``: feedback and results written in the caller's thread
  (actionlib's are queued, 50: under a goal flood results are lost), with the stall guard.
- ``stop_status_timer(tuning, server)``: actionlib's status timer (a rospy.Timer woken at every ROS time
  update, which dies when ROS time jumps back) is stopped; True when it was, and then the owner's control
  thread sends the status (``server.publish_status``, public). Plain: the timer runs as actionlib made it.
- ``bound_status(tuning, server, keep_s, coalesce)``: actionlib publishes the whole status list at every goal
  transition and keeps each finished goal in it for 5 s: under 200 goals/s that is 600 messages a second
  of 1000 statuses each. Here finished goals stay ``keep_s`` s, and the status goes out through
  ``coalesce(publish)`` (at most one per interval). The lean publish also breaks the cycle between a
  dropped StatusTracker and its HandleTrackerDeleter (Python holds C++'s weak pointer strongly), so
  reference counting frees a finished goal at once instead of at a rare full collection (otherwise a
  goal flood leaves megabytes behind: docs/benchmarks.md). Plain: actionlib's status list.
- ``forget_cancels_after(tuning, server, now)``: after a jump back to ``now``, a cancel-all stamped before it
  would cancel every new goal stamped before the old time; its stamp is brought back to ``now``.

Client (``actionlib.SimpleActionClient``): ``drop_feedback(tuning, client)`` unsubscribes its feedback (a
server may send it every control step; the dashboard only sends goals), True when done; the client can then
no longer ``wait_for_server`` (its owner judges the server by the status it hears).
"""
import rospy
from actionlib_msgs.msg import GoalStatusArray

from tutorial_controller.ros1.tuning.switch import feature
from tutorial_controller.ros1.tuning.publishers import make_synchronous


SYNC_RESULTS = 'sync-results'
STATUS_TIMER = 'status-timer'
STATUS_LIST = 'status-list'
LAST_CANCEL = 'last-cancel'
CLIENT_FEEDBACK = 'client-feedback'


@feature(SYNC_RESULTS)
def synchronous_results(tuning, server, stall_guard):
    for publisher in (server.feedback_pub, server.result_pub):
        make_synchronous(tuning, publisher, stall_guard)


@feature(STATUS_TIMER, fallback=False)
def stop_status_timer(tuning, server):
    with server.lock:
        if server.status_timer is None:
            return False
        server.status_timer.shutdown()
        server.status_timer = None
        return True


@feature(STATUS_LIST)
def bound_status(tuning, server, keep_s, coalesce):
    with server.lock:
        server.status_list_timeout = rospy.Duration.from_sec(keep_s)
        server.publish_status = coalesce(_lean_publish(tuning, server))


def _lean_publish(tuning, server):
    """actionlib's ``ActionServer.publish_status``, once through the list: the statuses of the goals whose
    handles are gone for less than ``status_list_timeout`` (or still held) go out; a finished goal from
    before a jump back (its handle went "after" now) is dropped too."""
    lock = server.lock

    @feature(STATUS_LIST)
    def lean(tuning):
        with lock:
            now = rospy.get_rostime()
            now_ns, keep_ns = now.to_nsec(), server.status_list_timeout.to_nsec()
            kept = []
            for tracker in server.status_list:
                gone = tracker.handle_destruction_time
                gone_ns = gone.secs * 1000000000 + gone.nsecs
                if gone_ns and (gone_ns + keep_ns < now_ns or gone_ns > now_ns):
                    tracker.handle_tracker = None   # the cycle with its deleter: freed now, not at a full GC
                    continue
                kept.append(tracker)
            server.status_list[:] = kept
            array = GoalStatusArray(status_list=[tracker.status for tracker in kept])
            array.header.stamp = now
            if server.status_pub is not None and not rospy.is_shutdown():
                server.status_pub.publish(array)
            return True

    def publish():
        if not lean(tuning):   # the internals went missing: actionlib's own publish from now on
            type(server).publish_status(server)
    return publish


@feature(LAST_CANCEL)
def forget_cancels_after(tuning, server, now):
    with server.lock:
        if server.last_cancel > now:
            server.last_cancel = now


@feature(CLIENT_FEEDBACK, fallback=False)
def drop_feedback(tuning, client):
    client.action_client.feedback_sub.unregister()
    return True
