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
from geometry_msgs.msg import Twist

from tutorial_controller.air2.goal_control import feedback_text, twist_problem
from tutorial_controller.msg import MotionControlAction, MotionControlGoal
from tutorial_controller.ros1.air2.server import ACTION_NAME
from tutorial_controller.ros1.goal_client import TopicGoalClient
from tutorial_controller.ros1.node import run_node


class Air2Client(TopicGoalClient):
    def __init__(self):
        TopicGoalClient.__init__(self, ACTION_NAME, MotionControlAction, 'cmd_vel', Twist, queue_size=10)

    def goal_from(self, twist):
        problem = twist_problem(twist)
        if problem:
            return None, problem
        return MotionControlGoal(x_dot=twist.linear.x, y_dot=twist.linear.y, theta_dot=twist.angular.z), None

    def feedback_text(self, fb):
        return feedback_text(fb)


def main():
    run_node('air2_client', Air2Client)
