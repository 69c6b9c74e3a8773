"""The chapter's ControllerClient, generalised: each message on a topic becomes a goal of an action.

Subclasses say how a message becomes a goal (``goal_from``) and how feedback reads (``feedback_text``);
this class waits for the server, sends each goal (which preempts the one before) and logs as the chapter's
doneCb / activeCb / feedbackCb do, feedback throttled. A message that cannot become a goal is logged as an
error and nothing is sent.

:ROS Parameters:
    ``~feedback_log_period`` (float, 1.0): s between feedback log lines.
"""
import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus

from tutorial_controller.params import Param, non_negative
from tutorial_controller.ros.node import read_private

STATE_NAMES = {value: name for name, value in vars(GoalStatus).items() if name.isupper()}
CLIENT_PARAMS = [Param('feedback_log_period', 1.0, float, non_negative)]


class TopicGoalClient(object):
    def __init__(self, action_name, action_class, topic, msg_class, queue_size=100):
        self._settings = read_private(CLIENT_PARAMS)
        self._name = rospy.get_name()
        self._client = actionlib.SimpleActionClient(action_name, action_class)
        rospy.loginfo('%s Waiting For Server...', self._name)
        while not self._client.wait_for_server(rospy.Duration(5.0)):
            if rospy.is_shutdown():
                return
            rospy.loginfo('%s still waiting for action server %s', self._name, rospy.resolve_name(action_name))
        rospy.loginfo('%s Got a Server...', self._name)
        self._sub = rospy.Subscriber(topic, msg_class, self._on_message, queue_size=queue_size, tcp_nodelay=True)

    def goal_from(self, msg):
        """(goal, None), or (None, why the message cannot become a goal)."""
        raise NotImplementedError

    def feedback_text(self, feedback):
        raise NotImplementedError

    def _on_message(self, msg):
        goal, problem = self.goal_from(msg)
        if problem:
            rospy.logerr('%s: %s: no goal sent', self._name, problem)
            return
        self._client.send_goal(goal, done_cb=self._on_done, active_cb=self._on_active,
                               feedback_cb=self._on_feedback)

    def _on_done(self, state, result):
        rospy.loginfo('Finished in state [%s]: %s', STATE_NAMES.get(state, state),
                      self._client.get_goal_status_text())
        rospy.loginfo('Result: %i', result.ok if result is not None else 0)

    def _on_active(self):
        rospy.loginfo('Goal just went active...')

    def _on_feedback(self, feedback):
        rospy.loginfo_throttle(self._settings['feedback_log_period'], self.feedback_text(feedback))
