#!/usr/bin/env python3
"""The fuzzy controller drives the simulated position servo through the demo's four setpoints (the
chapter's Fig. 20): per step, overshoot < 1 % and |steady-state error| < 0.01 rad after the hold."""
import unittest

import rospy
import rostest

from servo_test_support import ServoProbe, wait_until
from tutorial_controller.demo import PID_HOLD_S, PID_SETPOINTS, SETTLING_BAND, SETTLING_MIN_BAND
from tutorial_controller.msg import FuzzyControlAction, FuzzyControlGoal
from tutorial_controller.step_metrics import step_metrics

MAX_OVERSHOOT_PCT = 1.0
MAX_STEADY_STATE_ERROR = 0.01   # rad


class Convergence(unittest.TestCase):
    def test_demo_setpoints_without_overshoot(self):
        probe = ServoProbe('fuzzy_control', FuzzyControlAction, FuzzyControlGoal)
        self.assertTrue(probe.wait_for_server(), 'no fuzzy_control server')
        self.assertTrue(probe.wait_for_encoder(), 'no encoder')
        report = []
        for setpoint in PID_SETPOINTS:
            start = rospy.get_rostime().to_sec()
            handle = probe.send(setpoint)
            self.assertTrue(probe.wait_active(handle), 'goal %.2f never went active' % setpoint)
            self.assertTrue(wait_until(lambda: (probe.last_error() or (0,))[0] >= start + PID_HOLD_S, 120),
                            'simulated time stalled')
            with probe.lock:
                samples = [s for s in probe.errors if s[0] >= start and s[2] == setpoint]
            times = [s[0] for s in samples]
            positions = [s[3] for s in samples]
            m = step_metrics(times, positions, positions[0], setpoint, SETTLING_BAND, SETTLING_MIN_BAND)
            report.append(m)
            self.assertLess(m['overshoot_pct'], MAX_OVERSHOOT_PCT, 'step to %.2f: %r' % (setpoint, m))
            self.assertLess(abs(m['steady_state_error']), MAX_STEADY_STATE_ERROR, 'step to %.2f: %r' % (setpoint, m))
            self.assertIsNotNone(m['rise_time'], 'step to %.2f: %r' % (setpoint, m))
        for m in report:
            rospy.loginfo('fuzzy step %.2f -> %.2f: rise %s s, overshoot %.2f %%, settle %s s, ss error %+.4f',
                          m['start'], m['setpoint'], m['rise_time'], m['overshoot_pct'], m['settling_time'],
                          m['steady_state_error'])
        probe.cancel_all()


if __name__ == '__main__':
    rospy.init_node('fuzzy_convergence_test')
    rostest.rosrun('tutorial_controller', 'fuzzy_convergence', Convergence)
