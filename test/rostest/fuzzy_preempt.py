#!/usr/bin/env python3
"""FuzzyServer: a second goal preempts the first (PREEMPTED, ok false, with a reason) and takes over; a
cancel preempts too and leaves the position servo safe (the last command holds the measured angle)."""
import time
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from servo_test_support import STATE_NAMES, ServoProbe, wait_until
from tutorial_controller.msg import FuzzyControlAction, FuzzyControlGoal


class Preempt(unittest.TestCase):
    def test_second_goal_preempts_then_cancel_holds(self):
        probe = ServoProbe('fuzzy_control', FuzzyControlAction, FuzzyControlGoal)
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        first = probe.send(1.0)
        self.assertTrue(probe.wait_active(first))
        self.assertTrue(probe.wait_settled_near(1.0, 0.5, 30), 'the first goal does not move the servo')
        second = probe.send(-0.5)
        status, text, ok = probe.wait_terminal(first, 10)
        self.assertEqual(status, GoalStatus.PREEMPTED, STATE_NAMES.get(status))
        self.assertFalse(ok)
        self.assertIn('preempted by a new goal', text)
        self.assertTrue(probe.wait_active(second))
        self.assertTrue(probe.wait_settled_near(-0.5, 0.3, 30), 'the second goal does not take over')

        cancelled_at = time.monotonic()
        second.cancel()
        status, text, ok = probe.wait_terminal(second, 10)
        self.assertEqual(status, GoalStatus.PREEMPTED, STATE_NAMES.get(status))
        self.assertFalse(ok)
        self.assertIn('canceled', text)
        self.assertTrue(wait_until(lambda: probe.commands_since(cancelled_at), 5))
        time.sleep(0.5)   # nothing but the safe command may follow a cancel
        after = probe.commands_since(cancelled_at)
        self.assertLessEqual(len(after), 2, 'the server kept commanding after the cancel: %r' % after)
        measured = probe.last_error()[3]
        self.assertAlmostEqual(after[-1][2], measured, delta=0.05,
                               msg='safe command %r does not hold the measured %r' % (after[-1][2], measured))


if __name__ == '__main__':
    rospy.init_node('fuzzy_preempt_test')
    rostest.rosrun('tutorial_controller', 'fuzzy_preempt', Preempt)
