#!/usr/bin/env python3
"""A second goal preempts the first (PREEMPTED, ok false, with a reason); a cancel preempts too and
leaves the servo safe (velocity mode: a 0 command)."""
import time
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from servo_test_support import STATE_NAMES, ServoProbe, wait_until


class Preempt(unittest.TestCase):
    def test_second_goal_preempts_then_cancel(self):
        probe = ServoProbe()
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
        values = [c[2] for c in after]
        self.assertIn(0.0, values, after)
        # steps already under way when the cancel left may land first; after the safe command, nothing
        self.assertEqual(values.index(0.0), len(values) - 1, 'the server kept commanding after the cancel: %r' % after)


if __name__ == '__main__':
    rospy.init_node('pid_preempt_test')
    rostest.rosrun('tutorial_controller', 'pid_preempt', Preempt)
