#!/usr/bin/env python3
"""The PID converges on the simulated servo for the demo's four setpoints (chapter Fig. 11).

Stated tolerances, per step, after HOLD_S of simulated time: |steady-state error| <= 5 % of the step
(at least 0.03 rad), overshoot <= 10 %, 10-90 % rise reached.
"""
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from servo_server_scenarios import demo_setpoint_steps
from servo_test_support import ServoProbe
from tutorial_controller.lab.servo_experiment import converged


class Convergence(unittest.TestCase):
    def test_demo_setpoints_converge(self):
        probe = ServoProbe()

        def still_active(handle):
            self.assertEqual(probe.status(handle), GoalStatus.ACTIVE, handle.get_goal_status_text())

        def check_step(handle, setpoint, m):
            self.assertTrue(converged(m), 'step to %.2f: %r' % (setpoint, m))
            self.assertLessEqual(m['overshoot_pct'], 10.0, 'step to %.2f: %r' % (setpoint, m))
            self.assertIsNotNone(m['rise_time'], 'step to %.2f: %r' % (setpoint, m))

        demo_setpoint_steps(self, probe, 'pid_control', lambda t: rospy.get_rostime().to_sec() >= t, 20,
                            check_step, 'step', check_held=still_active)


if __name__ == '__main__':
    rospy.init_node('pid_convergence_test')
    rostest.rosrun('tutorial_controller', 'pid_convergence', Convergence)
