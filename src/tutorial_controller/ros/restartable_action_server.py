"""A SimpleActionServer that survives a simulator restart (ROS time jumping back).

Three things break in stock actionlib when /clock starts again from 0: SimpleActionServer drops every new
goal stamped before its last goal (all of them, after the jump); the status timer dies on
ROSTimeMovedBackwardsException, so new clients never see the server; and a "cancel all before t" from
before the jump would cancel the new goals too. ``RestartableSimpleActionServer`` hands a jump to its
owner (``on_time_jump``), keeps the status going, and ``forget_pre_jump_goals`` lets the owner clear the
old goals once it has ended the active one.
"""
import actionlib
import rospy
from actionlib.server_goal_handle import ServerGoalHandle


def time_jump_reason(now):
    """The terminal-state text of a goal ended by a jump back to ``now`` (a rospy.Time)."""
    return 'ROS time jumped back to %.3f s (simulator restart?): goal ended' % now.to_sec()


class RestartableSimpleActionServer(actionlib.SimpleActionServer):
    """SimpleActionServer that notices a ROS time jump back when a goal arrives.

    ``on_time_jump(now)`` (set by the owner) is called, under the action server's lock, before the goal is
    looked at: it ends the active goal and calls ``forget_pre_jump_goals(now)``. Only a goal older than the
    last one, which is also ahead of this node's clock, is taken for a jump: a client whose /clock runs a
    tick ahead of this node's stamps goals slightly in this node's future, and that is a goal switch, not
    a restart.
    """
    on_time_jump = None

    def internal_goal_callback(self, goal):
        now = rospy.get_rostime()
        last = self.current_goal
        if self.on_time_jump and last.get_goal():
            last_stamp = last.get_goal_id().stamp
            if goal.get_goal_id().stamp < last_stamp and last_stamp > now:
                self.on_time_jump(now)
        actionlib.SimpleActionServer.internal_goal_callback(self, goal)

    def start(self):
        actionlib.SimpleActionServer.start(self)
        self._restart_status_timer_on_time_jumps()

    def _restart_status_timer_on_time_jumps(self):
        # actionlib's status timer dies on ROSTimeMovedBackwardsException; without status messages new
        # clients never see the server. Replace it with one that resets instead.
        inner = self.action_server
        if getattr(inner, 'status_timer', None) is not None:
            inner.status_timer.shutdown()
            inner.status_timer = rospy.Timer(rospy.Duration(1.0 / inner.status_frequency),
                                             inner.publish_status_async, reset=True)

    def forget_pre_jump_goals(self, now):
        """After a jump back to ``now`` (the active goal already ended): the goals stamped before it no
        longer block new ones, and a cancel-all stamped before it no longer cancels them. Call with the
        action server's lock held. A goal that is waiting already (it arrived on the new clock) is kept."""
        if not self.is_new_goal_available():
            self.current_goal = ServerGoalHandle()
            self.next_goal = ServerGoalHandle()
        inner = self.action_server
        if inner.last_cancel > now:
            inner.last_cancel = now
