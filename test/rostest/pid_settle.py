#!/usr/bin/env python3
"""Opt-in success: with ~goal_tolerance 0.02 rad and ~settle_time 0.3 s the goal SUCCEEDS with ok true once
settled, and the servo is left at rest (a 0 command)."""
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from servo_test_support import STATE_NAMES, ServoProbe, goal_id, wait_until


class Settle(unittest.TestCase):
    def test_goal_succeeds_once_settled(self):
        probe = ServoProbe()
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        handle = probe.send(0.8)
        status, text, ok = probe.wait_terminal(handle, 60)
        self.assertEqual(status, GoalStatus.SUCCEEDED, '%s: %s' % (STATE_NAMES.get(status), text))
        self.assertTrue(ok)
        self.assertIn('within 0.0200 rad for 0.300 s', text)
        # the safe command travels on /motor/servo, not with the result: it may land a little later
        self.assertTrue(wait_until(lambda: probe.commands[-1][2] == 0.0, 5), probe.commands[-3:])
        with probe.lock:
            last_error = probe.errors[-1]
        self.assertLessEqual(abs(last_error[4]), 0.02)
        # settled for 0.3 s of simulated time: the steps of the server's last 0.3 s, by its own stamps (its
        # per-step feedback; the times this test hears /control/error bunch up under load), all within it
        ended = probe.ended_at(handle)
        with probe.lock:
            tail = [s for s in probe.steps if s[0] == goal_id(handle) and s[1] >= ended - 0.29]
        # under load the server skips the steps it is a period late for (7 of 29 seen, gaps of 0.12 s): the
        # tail needs enough of them to cover the span, not every one
        self.assertGreaterEqual(len(tail), 3, tail)
        self.assertLessEqual(tail[0][1], ended - 0.15, tail)
        self.assertTrue(all(abs(0.8 - s[2]) <= 0.02 for s in tail), tail)


if __name__ == '__main__':
    rospy.init_node('pid_settle_test')
    rostest.rosrun('tutorial_controller', 'pid_settle', Settle)
