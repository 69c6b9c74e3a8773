#!/usr/bin/env python3
"""The PID converges on the simulated servo for the demo's four setpoints (chapter Fig. 11).

Stated tolerances, per step, after HOLD_S of simulated time: |steady-state error| <= 5 % of the step
(at least 0.03 rad), overshoot <= 10 %, 10-90 % rise reached.
"""
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from servo_test_support import ServoProbe, wait_until
from tutorial_controller.demo import PID_HOLD_S, PID_SETPOINTS, SETTLING_BAND, SETTLING_MIN_BAND, converged
from tutorial_controller.step_metrics import step_metrics


class Convergence(unittest.TestCase):
    def test_demo_setpoints_converge(self):
        probe = ServoProbe()
        self.assertTrue(probe.wait_for_server(), 'no pid_control server')
        self.assertTrue(probe.wait_for_encoder(), 'no encoder')
        report = []
        for setpoint in PID_SETPOINTS:
            start = rospy.get_rostime().to_sec()
            handle = probe.send(setpoint)
            self.assertTrue(probe.wait_active(handle), 'goal %.2f never went active' % setpoint)
            self.assertTrue(wait_until(lambda: rospy.get_rostime().to_sec() >= start + PID_HOLD_S, 20),
                            'simulated time stalled')
            self.assertEqual(probe.status(handle), GoalStatus.ACTIVE, handle.get_goal_status_text())
            with probe.lock:
                samples = [s for s in probe.errors if s[0] >= start and s[2] == setpoint]
            times = [s[0] for s in samples]
            positions = [s[3] for s in samples]
            m = step_metrics(times, positions, positions[0], setpoint, SETTLING_BAND, SETTLING_MIN_BAND)
            report.append(m)
            self.assertTrue(converged(m), 'step to %.2f: %r' % (setpoint, m))
            self.assertLessEqual(m['overshoot_pct'], 10.0, 'step to %.2f: %r' % (setpoint, m))
            self.assertIsNotNone(m['rise_time'], 'step to %.2f: %r' % (setpoint, m))
        for m in report:
            rospy.loginfo('step %.2f -> %.2f: rise %s s, overshoot %.2f %%, settle %s s, ss error %+.4f',
                          m['start'], m['setpoint'], m['rise_time'], m['overshoot_pct'], m['settling_time'],
                          m['steady_state_error'])
        probe.cancel_all()


if __name__ == '__main__':
    rospy.init_node('pid_convergence_test')
    rostest.rosrun('tutorial_controller', 'pid_convergence', Convergence)
