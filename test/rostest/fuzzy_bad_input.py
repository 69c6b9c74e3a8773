#!/usr/bin/env python3
"""FuzzyServer bad goals: non-finite and outside ~position_limits are ABORTED with a reason and never
run through the fuzzy law; NaN on /cmd_pos makes FuzzyClient send nothing; the server goes on."""
import math
import unittest

import rospy
import rostest

from servo_server_scenarios import bad_goals_abort, client_drops_nan, record_goal_positions
from servo_test_support import ServoProbe
from tutorial_controller.msg import FuzzyControlAction, FuzzyControlActionGoal, FuzzyControlGoal

BAD_GOALS = ((float('nan'), 'not a finite number'), (float('-inf'), 'not a finite number'),
             (4.0, 'outside ~position_limits'))


class BadInput(unittest.TestCase):
    def test_bad_goals_abort_and_the_server_goes_on(self):
        probe = ServoProbe('fuzzy_control', FuzzyControlAction, FuzzyControlGoal)
        goals_seen = record_goal_positions('/fuzzy_control/goal', FuzzyControlActionGoal)
        bad_goals_abort(self, probe, BAD_GOALS)
        with probe.lock:
            self.assertFalse(probe.errors, 'a bad goal reached the control loop: %r' % probe.errors[:3])
            # Position mode: an abort's safe command holds the measured angle (the servo starts at 0).
            self.assertTrue(all(abs(c[2]) < 1e-3 for c in probe.commands), probe.commands)

        client_drops_nan(self, probe, goals_seen, len(BAD_GOALS), '/FuzzyClient', 0.02)
        with probe.lock:
            self.assertTrue(all(math.isfinite(c[2]) for c in probe.commands))


if __name__ == '__main__':
    rospy.init_node('fuzzy_bad_input_test')
    rostest.rosrun('tutorial_controller', 'fuzzy_bad_input', BadInput)
