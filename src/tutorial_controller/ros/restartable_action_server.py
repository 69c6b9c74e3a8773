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

from tutorial_controller.ros import rospy_internals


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

    def internal_goal_callback(self, goal):   # overrides actionlib's (rospy_internals.REQUIRED)
        now = rospy.get_rostime()
        if self.on_time_jump:
            try:
                last_stamp = rospy_internals.current_goal_stamp(self)
            except rospy_internals.InternalsMissing as error:
                rospy_internals.report_missing(error)
                last_stamp = None
            if last_stamp is not None and goal.get_goal_id().stamp < last_stamp and last_stamp > now:
                self.on_time_jump(now)
        actionlib.SimpleActionServer.internal_goal_callback(self, goal)

    def start(self):
        actionlib.SimpleActionServer.start(self)
        # actionlib's status timer dies on ROSTimeMovedBackwardsException; without status messages new
        # clients never see the server. Replace it with one that resets instead.
        try:
            rospy_internals.replace_status_timer(self)
        except rospy_internals.InternalsMissing as error:
            rospy_internals.report_missing(error)

    def forget_pre_jump_goals(self, now):
        """After a jump back to ``now`` (the active goal already ended): the goals stamped before it no
        longer block new ones, and a cancel-all stamped before it no longer cancels them. Call with the
        action server's lock held. A goal that is waiting already (it arrived on the new clock) is kept."""
        try:
            if not self.is_new_goal_available():
                rospy_internals.clear_goal_handles(self)
            rospy_internals.clamp_last_cancel(self, now)
        except rospy_internals.InternalsMissing as error:
            rospy_internals.report_missing(error)
