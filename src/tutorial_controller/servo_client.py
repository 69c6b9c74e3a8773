"""Generic servo action client: each ``/cmd_pos`` value becomes a goal (the chapter's ControllerClient).

``TutorialClient`` (action ``pid_control``) and ``FuzzyClient`` (``fuzzy_control``) are this class with
another action; the callbacks log as the chapter's doneCb / activeCb / feedbackCb do, feedback
throttled.

:Subscribed topics:
    ``/cmd_pos`` (std_msgs/Float64): setpoint in rad; a non-finite value is logged as an error and
    nothing is sent.
:ROS Parameters:
    ``~feedback_log_period`` (float, 1.0): s between feedback log lines.
"""
import math

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from std_msgs.msg import Float64

from tutorial_controller.params import Param, non_negative, read_private

STATE_NAMES = {value: name for name, value in vars(GoalStatus).items() if name.isupper()}
CLIENT_PARAMS = [Param('feedback_log_period', 1.0, float, non_negative)]


class ServoClient(object):
    def __init__(self, action_name, action_class, goal_class):
        self._settings = read_private(CLIENT_PARAMS)
        self._goal_class = goal_class
        self._name = rospy.get_name()
        self._client = actionlib.SimpleActionClient(action_name, action_class)
        rospy.loginfo('%s Waiting For Server...', self._name)
        while not self._client.wait_for_server(rospy.Duration(5.0)):
            if rospy.is_shutdown():
                return
            rospy.loginfo('%s still waiting for action server %s', self._name, action_name)
        rospy.loginfo('%s Got a Server...', self._name)
        self._goal_sub = rospy.Subscriber('/cmd_pos', Float64, self._on_cmd_pos, queue_size=100,
                                          tcp_nodelay=True)

    def _on_cmd_pos(self, msg):
        if not math.isfinite(msg.data):
            rospy.logerr('%s: /cmd_pos %r is not a finite angle: no goal sent', self._name, msg.data)
            return
        goal = self._goal_class()
        goal.position = msg.data
        self._client.send_goal(goal, done_cb=self._on_done, active_cb=self._on_active,
                               feedback_cb=self._on_feedback)

    def _on_done(self, state, result):
        rospy.loginfo('Finished in state [%s]: %s', STATE_NAMES.get(state, state),
                      self._client.get_goal_status_text())
        rospy.loginfo('Result: %i', result.ok if result is not None else 0)

    def _on_active(self):
        rospy.loginfo('Goal just went active...')

    def _on_feedback(self, feedback):
        rospy.loginfo_throttle(self._settings['feedback_log_period'],
                               'Got Feedback of Progress to Goal: position: %f' % feedback.position)


def run(node_name, action_name, action_class, goal_class):
    """A client node's whole main()."""
    rospy.init_node(node_name)
    ServoClient(action_name, action_class, goal_class)
    rospy.spin()


def main():
    from tutorial_controller.msg import TutorialAction, TutorialGoal
    run('TutorialClient', 'pid_control', TutorialAction, TutorialGoal)
