"""AIR-2's action client on ROS 2 (rclpy node ``air2_client``): each ``cmd_vel`` (geometry_msgs/Twist)
becomes an ``air2_control`` goal, as ``ros1.air2.client`` does on rospy (linear.x, linear.y, angular.z = the
chapter's xi_G; a Twist with a non-finite or an out-of-plane component is logged as an error and nothing
is sent). Start it in the robot's namespace::

    python -m tutorial_controller.ros2.air2.client --ros-args -r __ns:=/air2

:ROS Parameters:
    ``~feedback_log_period`` (float, 1.0): s between feedback log lines.
"""
from geometry_msgs.msg import Twist
from tutorial_controller_interfaces.action import MotionControl

from tutorial_controller.air2.goal_control import feedback_text, twist_problem
from tutorial_controller.air2.server_settings import ACTION_NAME
from tutorial_controller.ros2.goal_client import run_client


def main(argv=None):
    pass

    def goal_from(twist):
        problem = twist_problem(twist)
        if problem:
            return None, problem
        return MotionControl.Goal(x_dot=twist.linear.x, y_dot=twist.linear.y, theta_dot=twist.angular.z), None
    run_client('air2_client', ACTION_NAME, MotionControl, 'cmd_vel', Twist, goal_from, feedback_text, argv)


if __name__ == '__main__':
    main()
