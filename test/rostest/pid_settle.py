#!/usr/bin/env python3
"""Opt-in success: with ~goal_tolerance 0.02 rad and ~settle_time 0.3 s the goal SUCCEEDS with ok true once
settled, and the servo is left at rest (a 0 command)."""
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from servo_test_support import STATE_NAMES, ServoProbe, goal_id, wait_until

PERIOD = 0.01   # s: the server's ~rate 100 Hz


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
        # settled for 0.3 s of simulated time, by the server's own stamps (its per-step feedback; the times
        # this test hears /control/error bunch up under load): the goal's last run of steps within the
        # tolerance spans 0.3 s, less one period (a feedback stamp is its publishing time, up to a period
        # after the step's). Under load the server skips the steps it is a period late for: the run's ends
        # are the evidence, not its count.
        ended = probe.ended_at(handle)
        with probe.lock:
            mine = [s for s in probe.steps if s[0] == goal_id(handle)]
        run = []
        for step in reversed(mine):
            if abs(0.8 - step[2]) > 0.02:
                break
            run.insert(0, step)
        self.assertGreaterEqual(len(run), 2, mine[-5:])
        self.assertLessEqual(run[0][1], ended - 0.3 + PERIOD, (ended, run[:3], mine[-len(run) - 2:-len(run)]))


if __name__ == '__main__':
    rospy.init_node('pid_settle_test')
    rostest.rosrun('tutorial_controller', 'pid_settle', Settle)
