"""Node FuzzyClient: the chapter's fuzzy client, ``servo.client`` on action ``fuzzy_control``.

Each ``/cmd_pos`` (std_msgs/Float64) value becomes a FuzzyControl goal; see ``servo.client`` for the
topics, the ``~feedback_log_period`` param and the logging.
"""
from tutorial_controller.servo.client import run


def main():
    from tutorial_controller.msg import FuzzyControlAction, FuzzyControlGoal
    run('FuzzyClient', 'fuzzy_control', FuzzyControlAction, FuzzyControlGoal)
