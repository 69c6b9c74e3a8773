"""AIR-2's action client (node ``air2_client``): each ``cmd_vel`` becomes an ``air2_control`` goal.

As the servo client does with ``/cmd_pos``: waits for the server, then sends every Twist as a goal
(linear.x, linear.y, angular.z = the chapter's xi_G in the body frame), which preempts the one before.
The done, active and feedback callbacks log as the chapter's client does (feedback throttled).

:Subscribed topics:
    ``cmd_vel`` (geometry_msgs/Twist): linear.x, linear.y (m/s) and angular.z (rad/s); the other
    components must be 0 (AIR-2 cannot leave its tank's surface): a message with a non-finite or a
    nonzero linear.z / angular.x / angular.y is logged as an error and nothing is sent.
:ROS Parameters:
    ``~feedback_log_period`` (float, 1.0): s between feedback log lines.
"""
import math

import actionlib
import rospy
from geometry_msgs.msg import Twist

from tutorial_controller.params import read_private
from tutorial_controller.servo_client import CLIENT_PARAMS, STATE_NAMES
from tutorial_controller.air2.server import ACTION_NAME


def twist_problem(twist):
    """Why a Twist cannot become a goal, or None."""
    values = (twist.linear.x, twist.linear.y, twist.linear.z, twist.angular.x, twist.angular.y, twist.angular.z)
    if not all(math.isfinite(v) for v in values):
        return 'cmd_vel %r is not finite' % (values,)
    if any(v != 0.0 for v in (twist.linear.z, twist.angular.x, twist.angular.y)):
        return 'cmd_vel has linear.z/angular.x/angular.y %r: AIR-2 moves only in its tangent plane' % (
            (twist.linear.z, twist.angular.x, twist.angular.y),)
    return None


class Air2Client(object):
    def __init__(self):
        from tutorial_controller.msg import MotionControlAction
        self._settings = read_private(CLIENT_PARAMS)
        self._name = rospy.get_name()
        self._client = actionlib.SimpleActionClient(ACTION_NAME, MotionControlAction)
        rospy.loginfo('%s Waiting For Server...', self._name)
        while not self._client.wait_for_server(rospy.Duration(5.0)):
            if rospy.is_shutdown():
                return
            rospy.loginfo('%s still waiting for action server %s', self._name, rospy.resolve_name(ACTION_NAME))
        rospy.loginfo('%s Got a Server...', self._name)
        self._sub = rospy.Subscriber('cmd_vel', Twist, self._on_cmd_vel, queue_size=10, tcp_nodelay=True)

    def _on_cmd_vel(self, twist):
        from tutorial_controller.msg import MotionControlGoal
        problem = twist_problem(twist)
        if problem:
            rospy.logerr('%s: %s: no goal sent', self._name, problem)
            return
        goal = MotionControlGoal(x_dot=twist.linear.x, y_dot=twist.linear.y, theta_dot=twist.angular.z)
        self._client.send_goal(goal, done_cb=self._on_done, active_cb=self._on_active,
                               feedback_cb=self._on_feedback)

    def _on_done(self, state, result):
        rospy.loginfo('Finished in state [%s]: %s', STATE_NAMES.get(state, state),
                      self._client.get_goal_status_text())
        rospy.loginfo('Result: %i', result.ok if result is not None else 0)

    def _on_active(self):
        rospy.loginfo('Goal just went active...')

    def _on_feedback(self, fb):
        rospy.loginfo_throttle(self._settings['feedback_log_period'],
                               'Got Feedback: xi_R (%.4f, %.4f, %.4f), %s motion, %s' % (
                                   fb.x_dot, fb.y_dot, fb.theta_dot, fb.mode, fb.phase))


def main():
    rospy.init_node('air2_client')
    Air2Client()
    rospy.spin()
