"""A SimpleActionServer that survives a simulator restart (ROS time jumping back) and a goal flood.

Three things break in stock actionlib when /clock starts again from 0: SimpleActionServer drops every new
goal stamped before its last goal (all of them, after the jump); the status timer dies on
ROSTimeMovedBackwardsException, so new clients never see the server; and a "cancel all before t" from
before the jump would cancel the new goals too. ``RestartableSimpleActionServer`` stops actionlib's
status timer (a thread that rospy wakes at every ROS time update) and lets its owner's control thread
send the status every ``status_period`` s (``publish_status_heartbeat``), across jumps too,
calls its owner's ``before_goal()`` (under the action server's lock) before it looks at a goal, so that
a jump the owner's clock has seen is handled first, and ``forget_pre_jump_goals`` lets the owner clear
the old goals once it has ended the active one.

What is evidence of a restart: only this node's own clock going back (``control_loop.StepClock``). A goal
stamp is the sending client's clock, which may run a tick ahead of or behind this node's; goals from
several clients whose stamps are out of order are handled as actionlib defines: a goal stamped before the
current (or next) goal is canceled on arrival ("canceled because another goal was received"), whatever
order they arrive in.

Under a goal flood actionlib's status publishing is the cost (see ``rospy_internals.bound_status``):
finished goals stay ``STATUS_LIST_TIMEOUT`` s in the status list, and a status message goes out at most
every ``STATUS_COALESCE_S`` wall seconds at goal transitions (``CoalescedStatus``; ``flush()`` sends one
that was held back; the 5 Hz status timer does too).
"""
import time

import actionlib
import rospy

from tutorial_controller.ros import rospy_internals

STATUS_LIST_TIMEOUT = 1.0   # s of ROS time a finished goal stays in the status list (actionlib: 5 s)
STATUS_COALESCE_S = 0.05    # wall s between two status messages sent at goal transitions (actionlib: 0)


def time_jump_reason(now):
    """The terminal-state text of a goal ended by a jump back to ``now`` (a rospy.Time)."""
    return 'ROS time jumped back to %.3f s (simulator restart?): goal ended' % now.to_sec()


class CoalescedStatus(object):
    """Stands for actionlib's ``publish_status``: sends at once unless one went out less than
    ``interval`` wall s ago; then the next call, or ``flush()``, sends it."""

    def __init__(self, publish, interval=STATUS_COALESCE_S, wall=time.monotonic):
        self._publish, self._interval, self._wall = publish, interval, wall
        self._last = None
        self.pending = False

    def __call__(self):
        now = self._wall()
        if self._last is not None and now - self._last < self._interval:
            self.pending = True
            return
        self._last, self.pending = now, False
        self._publish()

    def flush(self):
        if self.pending:
            self()


class RestartableSimpleActionServer(actionlib.SimpleActionServer):
    """See the module docstring."""
    before_goal = None
    status = None          # the CoalescedStatus once started
    status_period = None   # s of ROS time between status messages the owner sends; None: none
    _heartbeat = None

    def internal_goal_callback(self, goal):   # overrides actionlib's (rospy_internals.REQUIRED)
        if self.before_goal:
            self.before_goal()
        actionlib.SimpleActionServer.internal_goal_callback(self, goal)

    def start(self):
        actionlib.SimpleActionServer.start(self)
        try:   # after actionlib's start, which sets status_list_timeout from its parameter (5 s)
            with rospy_internals.action_lock(self):
                rospy_internals.bound_status(self, rospy.Duration.from_sec(STATUS_LIST_TIMEOUT), self._coalesce)
        except rospy_internals.InternalsMissing as error:
            rospy_internals.report_missing(error)
        try:
            self.status_period, self._heartbeat = rospy_internals.take_status_timer(self)
        except rospy_internals.InternalsMissing as error:
            rospy_internals.report_missing(error)

    def publish_status_heartbeat(self):
        if self._heartbeat is not None:
            self._heartbeat(None)

    def _coalesce(self, publish):
        self.status = CoalescedStatus(publish)
        return self.status

    def flush_status(self):
        if self.status is not None:
            self.status.flush()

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
