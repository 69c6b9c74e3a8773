#!/usr/bin/env python3
"""A second goal preempts the first (PREEMPTED, ok false, with a reason); a cancel preempts too and
leaves the servo safe (velocity mode: a 0 command)."""
import unittest

import rospy
import rostest

from servo_server_scenarios import preempt_then_cancel
from servo_test_support import ServoProbe


class Preempt(unittest.TestCase):
    def test_second_goal_preempts_then_cancel(self):
        # velocity mode: the safe command, the last one, is a stop
        self.assertEqual(preempt_then_cancel(self, ServoProbe()), 0.0)


if __name__ == '__main__':
    rospy.init_node('pid_preempt_test')
    rostest.rosrun('tutorial_controller', 'pid_preempt', Preempt)
