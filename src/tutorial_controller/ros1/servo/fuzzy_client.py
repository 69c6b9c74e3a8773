"""Node FuzzyClient: the chapter's fuzzy client, ``ros1.servo.client`` on action ``fuzzy_control``.

Each ``/cmd_pos`` (std_msgs/Float64) value becomes a FuzzyControl goal; see ``ros1.servo.client`` for the
topics, the ``~feedback_log_period`` param and the logging.
"""
from tutorial_controller.msg import FuzzyControlAction, FuzzyControlGoal
from tutorial_controller.ros1.servo.client import run


def main():
    run('FuzzyClient', 'fuzzy_control', FuzzyControlAction, FuzzyControlGoal)
