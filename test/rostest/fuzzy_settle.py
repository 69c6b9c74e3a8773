#!/usr/bin/env python3
"""FuzzyServer with ~goal_tolerance 0.01 rad (~settle_time 0.5 s): a goal SUCCEEDS with ok true once the
error stayed within the tolerance, and the servo is then within it; no earlier."""
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from servo_test_support import STATE_NAMES, ServoProbe, goal_id
from tutorial_controller.msg import FuzzyControlAction, FuzzyControlGoal


class Settle(unittest.TestCase):
    def test_goal_succeeds_once_settled(self):
        probe = ServoProbe('fuzzy_control', FuzzyControlAction, FuzzyControlGoal)
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        start = rospy.get_rostime().to_sec()
        handle = probe.send(0.8)
        status, text, ok = probe.wait_terminal(handle, 40)
        self.assertEqual(status, GoalStatus.SUCCEEDED, '%s: %s' % (STATE_NAMES.get(status), text))
        self.assertTrue(ok)
        self.assertIn('within 0.0100 rad', text)
        with probe.lock:
            samples = [s for s in probe.errors if s[2] == 0.8]
        self.assertLessEqual(abs(samples[-1][4]), 0.01)
        # judged on the server's own steps (their feedback stamps and positions), not on when this test
        # heard /control/error (those times bunch up under load): the steps since the last one outside the
        # tolerance span settle_time, less one control period
        ended = probe.ended_at(handle)
        with probe.lock:
            steps = [s for s in probe.steps if s[0] == goal_id(handle)]
        outside = [s[1] for s in steps if abs(0.8 - s[2]) > 0.01]
        self.assertTrue(outside, 'the goal started settled: %r' % steps[:3])
        self.assertGreaterEqual(ended - max(outside), 0.5 - 0.01, 'succeeded before settle_time')
        self.assertGreater(samples[-1][0] - start, 1.0, 'a 0.8 rad step cannot settle that fast')


if __name__ == '__main__':
    rospy.init_node('fuzzy_settle_test')
    rostest.rosrun('tutorial_controller', 'fuzzy_settle', Settle)
