"""AIR-2's action client (node ``air2_client``): each ``cmd_vel`` becomes an ``air2_control`` goal.

As the servo client does with ``/cmd_pos`` (both are ``goal_client.TopicGoalClient``): waits for the
server, then sends every Twist as a goal (linear.x, linear.y, angular.z = the chapter's xi_G in the body
frame), which preempts the one before.

:Subscribed topics:
    ``cmd_vel`` (geometry_msgs/Twist): linear.x, linear.y (m/s) and angular.z (rad/s); the other
    components must be 0 (AIR-2 cannot leave its tank's surface): a message with a non-finite or a
    nonzero linear.z / angular.x / angular.y is logged as an error and nothing is sent.
:ROS Parameters:
    ``~feedback_log_period`` (float, 1.0): s between feedback log lines.
"""
import math

from geometry_msgs.msg import Twist

from tutorial_controller.ros.goal_client import TopicGoalClient
from tutorial_controller.ros.node import run_node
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


class Air2Client(TopicGoalClient):
    def __init__(self):
        from tutorial_controller.msg import MotionControlAction
        TopicGoalClient.__init__(self, ACTION_NAME, MotionControlAction, 'cmd_vel', Twist, queue_size=10)

    def goal_from(self, twist):
        from tutorial_controller.msg import MotionControlGoal
        problem = twist_problem(twist)
        if problem:
            return None, problem
        return MotionControlGoal(x_dot=twist.linear.x, y_dot=twist.linear.y, theta_dot=twist.angular.z), None

    def feedback_text(self, fb):
        return 'Got Feedback: xi_R (%.4f, %.4f, %.4f), %s motion, %s' % (
            fb.x_dot, fb.y_dot, fb.theta_dot, fb.mode, fb.phase)


def main():
    run_node('air2_client', Air2Client)
