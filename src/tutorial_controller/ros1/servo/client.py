"""Generic servo action client: each ``/cmd_pos`` value becomes a goal (the chapter's ControllerClient).

``TutorialClient`` (action ``pid_control``) and ``FuzzyClient`` (``fuzzy_control``) are this class with
another action; logging and throttling are ``ros1.goal_client.TopicGoalClient``'s.

:Subscribed topics:
    ``/cmd_pos`` (std_msgs/Float64): setpoint in rad; a non-finite value is logged as an error and
    nothing is sent.
:ROS Parameters:
    ``~feedback_log_period`` (float, 1.0): s between feedback log lines.
"""
from std_msgs.msg import Float64

from tutorial_controller.msg import TutorialAction, TutorialGoal
from tutorial_controller.ros1.goal_client import TopicGoalClient
from tutorial_controller.ros1.node import run_node
from tutorial_controller.servo.control import feedback_text, setpoint_problem


class ServoClient(TopicGoalClient):
    def __init__(self, action_name, action_class, goal_class):
        self._goal_class = goal_class
        TopicGoalClient.__init__(self, action_name, action_class, '/cmd_pos', Float64)

    def goal_from(self, msg):
        problem = setpoint_problem(msg.data)
        if problem:
            return None, problem
        goal = self._goal_class()
        goal.position = msg.data
        return goal, None

    def feedback_text(self, feedback):
        return feedback_text(feedback)


def run(node_name, action_name, action_class, goal_class):
    """A client node's whole main()."""
    run_node(node_name, lambda: ServoClient(action_name, action_class, goal_class))


def main():
    run('TutorialClient', 'pid_control', TutorialAction, TutorialGoal)
