"""The chapter's clients on ROS 2 (rclpy nodes ``TutorialClient``, action ``pid_control``; ``FuzzyClient``,
``fuzzy_control``): each ``/cmd_pos`` (std_msgs/Float64) value becomes a goal, as ``ros1.servo.client`` does on
rospy; a non-finite value is logged as an error and nothing is sent (``ros2.goal_client``)::

    python -m tutorial_controller.ros2.servo.client pid
    python -m tutorial_controller.ros2.servo.client fuzzy

:ROS Parameters:
    ``~feedback_log_period`` (float, 1.0): s between feedback log lines.
"""
import sys

from std_msgs.msg import Float64
from tutorial_controller_interfaces import action

from tutorial_controller.ros2.goal_client import run_client
from tutorial_controller.servo.control import feedback_text, setpoint_problem


CLIENTS = {'pid': ('TutorialClient', 'pid_control', 'Tutorial'), 'fuzzy': ('FuzzyClient', 'fuzzy_control', 'FuzzyControl')}


def main(argv=None):
    argv = list(sys.argv if argv is None else argv)
    if len(argv) < 2 or argv[1] not in CLIENTS:
        sys.exit('usage: python -m tutorial_controller.ros2.servo.client {pid,fuzzy} [--ros-args ...]')
    node_name, action_name, kind = CLIENTS[argv.pop(1)]
    action_type = getattr(action, kind)

    def goal_from(msg):
        problem = setpoint_problem(msg.data)
        return (None, problem) if problem else (action_type.Goal(position=msg.data), None)
    run_client(node_name, action_name, action_type, '/cmd_pos', Float64, goal_from, feedback_text, argv)


if __name__ == '__main__':
    main()
