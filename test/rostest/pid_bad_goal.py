#!/usr/bin/env python3
"""Bad goals: a non-finite goal and one outside ~position_limits are ABORTED with a reason and never
commanded; NaN on /cmd_pos makes TutorialClient log an error and send nothing; the server goes on."""
import math
import unittest

import rospy
import rostest

from servo_server_scenarios import bad_goals_abort, client_drops_nan, record_goal_positions
from servo_test_support import ServoProbe
from tutorial_controller.msg import TutorialActionGoal

BAD_GOALS = ((float('nan'), 'not a finite number'), (float('inf'), 'not a finite number'),
             (4.0, 'outside ~position_limits'))


class BadGoal(unittest.TestCase):
    def test_bad_goals_abort_and_the_server_goes_on(self):
        probe = ServoProbe()
        goals_seen = record_goal_positions('/pid_control/goal', TutorialActionGoal)
        bad_goals_abort(self, probe, BAD_GOALS)
        with probe.lock:
            self.assertFalse([e for e in probe.errors if not math.isfinite(e[2]) or e[2] == 4.0])
            self.assertTrue(all(c[2] == 0.0 for c in probe.commands), 'only safe commands so far')

        # NaN through the chapter's client: nothing reaches the server.
        client_drops_nan(self, probe, goals_seen, len(BAD_GOALS), '/TutorialClient', 0.05)


if __name__ == '__main__':
    rospy.init_node('pid_bad_goal_test')
    rostest.rosrun('tutorial_controller', 'pid_bad_goal', BadGoal)
