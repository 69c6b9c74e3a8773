#!/usr/bin/env python3
"""FuzzyServer: a second goal preempts the first (PREEMPTED, ok false, with a reason) and takes over; a
cancel preempts too and leaves the position servo safe (the last command holds the measured angle)."""
import unittest

import rospy
import rostest

from servo_server_scenarios import preempt_then_cancel
from servo_test_support import ServoProbe
from tutorial_controller.msg import FuzzyControlAction, FuzzyControlGoal


class Preempt(unittest.TestCase):
    def test_second_goal_preempts_then_cancel_holds(self):
        probe = ServoProbe('fuzzy_control', FuzzyControlAction, FuzzyControlGoal)
        safe = preempt_then_cancel(self, probe)
        measured = probe.last_error()[3]
        self.assertAlmostEqual(safe, measured, delta=0.05,
                               msg='safe command %r does not hold the measured %r' % (safe, measured))


if __name__ == '__main__':
    rospy.init_node('fuzzy_preempt_test')
    rostest.rosrun('tutorial_controller', 'fuzzy_preempt', Preempt)
