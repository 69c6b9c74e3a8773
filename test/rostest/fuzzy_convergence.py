#!/usr/bin/env python3
"""The fuzzy controller drives the simulated position servo through the demo's four setpoints (the
chapter's Fig. 20): per step, overshoot < 1 % and |steady-state error| < 0.01 rad after the hold."""
import unittest

import rospy
import rostest

from servo_server_scenarios import demo_setpoint_steps
from servo_test_support import ServoProbe
from tutorial_controller.msg import FuzzyControlAction, FuzzyControlGoal

MAX_OVERSHOOT_PCT = 1.0
MAX_STEADY_STATE_ERROR = 0.01   # rad


class Convergence(unittest.TestCase):
    def test_demo_setpoints_without_overshoot(self):
        probe = ServoProbe('fuzzy_control', FuzzyControlAction, FuzzyControlGoal)

        def check_step(handle, setpoint, m):
            self.assertLess(m['overshoot_pct'], MAX_OVERSHOOT_PCT, 'step to %.2f: %r' % (setpoint, m))
            self.assertLess(abs(m['steady_state_error']), MAX_STEADY_STATE_ERROR, 'step to %.2f: %r' % (setpoint, m))
            self.assertIsNotNone(m['rise_time'], 'step to %.2f: %r' % (setpoint, m))

        # the hold is over once the servo's own data (/control/error) says so
        demo_setpoint_steps(self, probe, 'fuzzy_control', lambda t: (probe.last_error() or (0,))[0] >= t, 120,
                            check_step, 'fuzzy step')


if __name__ == '__main__':
    rospy.init_node('fuzzy_convergence_test')
    rostest.rosrun('tutorial_controller', 'fuzzy_convergence', Convergence)
