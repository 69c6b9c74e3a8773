#!/usr/bin/env python3
"""dynamic_reconfigure changes kp and ki while a goal runs, without a bump in /motor/servo, and the new
gains act: at the next goal switch the command steps by the new kp times the step of the error."""
import time
import unittest

import rospy
import rostest
from dynamic_reconfigure.client import Client

from servo_test_support import ServoProbe, wait_until


class Reconfigure(unittest.TestCase):
    def test_bumpless_gain_change(self):
        probe = ServoProbe()
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        reconfigure = Client('/TutorialServer', timeout=30)
        probe.send(1.0)
        # on the way (e ~ 0.3, errSum ~ 0.5): a change that is not bumpless steps the command by
        # dkp*e + dki*errSum ~ 0.45 + 0.2; a normal 10 ms step changes it by ~0.015
        self.assertTrue(probe.wait_settled_near(1.0, 0.35, 30))
        before = time.monotonic()
        config = reconfigure.update_configuration({'kp': 3.0, 'ki': 0.5})
        after = time.monotonic()
        self.assertEqual((config['kp'], config['ki']), (3.0, 0.5))
        # the window closes with the first command heard after it, not after a guessed pause
        self.assertTrue(wait_until(lambda: probe.commands_since(after + 0.1), 5))
        with probe.lock:
            window = [c for c in probe.commands if before - 0.1 <= c[1] <= after + 0.1]
            error = [e for e in probe.errors if e[1] <= before][-1][4]
        jumps = [abs(b[2] - a[2]) for a, b in zip(window, window[1:])]
        self.assertGreater(len(window), 3, window)
        # the bound: half the P term's step alone (dkp * e) that a change without the integral's absorption
        # makes, at least 0.1. A step that comes late (a loaded machine skips steps) moves the command by
        # several steps' worth; a bump by dkp * e + dki * errSum, twice the bound or more
        bound = max(0.1, 0.5 * (3.0 - 1.5) * abs(error))
        self.assertLess(max(jumps), bound, 'a bump at the gain change (error %.4f, bound %.3f): %r' % (
            error, bound, jumps))

        # The new gains act: at a goal switch the integral does not move (no time elapsed), so the
        # command steps by kp times the step of the error.
        started = time.monotonic()
        probe.send(0.0)
        self.assertTrue(wait_until(lambda: any(e[2] == 0.0 for e in probe.samples_since(started)), 5))
        with probe.lock:
            old_error = [e for e in probe.errors if e[2] == 1.0][-1]
            new_error = next(e for e in probe.errors if e[1] >= started and e[2] == 0.0)
            # the new goal's first command is the one that jumps (the integral does not move at once); from
            # the last command heard before the goal was sent (an old goal's, however sparse the steps)
            first = max(i for i, c in enumerate(probe.commands) if c[1] < started)
            after = [c[2] for c in probe.commands[first:]]
            jump = next(i for i in range(1, len(after)) if abs(after[i] - after[i - 1]) > 1.0)
            old_command, new_command = after[jump - 1], after[jump]
        kp = (new_command - old_command) / (new_error[4] - old_error[4])
        self.assertAlmostEqual(kp, 3.0, delta=0.3, msg='command %.4f -> %.4f for error %.4f -> %.4f' % (
            old_command, new_command, old_error[4], new_error[4]))
        probe.cancel_all()

    def test_nan_gain_is_refused_and_the_gains_in_force_reported(self):
        probe = ServoProbe()
        self.assertTrue(probe.wait_for_server())
        reconfigure = Client('/TutorialServer', timeout=30)
        before = reconfigure.get_configuration(timeout=10)
        config = reconfigure.update_configuration({'kp': float('nan')})
        self.assertEqual(config['kp'], before['kp'])     # what the server reports back: the kp in force
        self.assertEqual(reconfigure.get_configuration(timeout=10)['kp'], before['kp'])
        config = reconfigure.update_configuration({'kp': 2.5})   # and it still takes a good one
        self.assertEqual(config['kp'], 2.5)


if __name__ == '__main__':
    rospy.init_node('pid_reconfigure_test')
    rostest.rosrun('tutorial_controller', 'pid_reconfigure', Reconfigure)
