#!/usr/bin/env python3
"""The PID converges on the simulated servo for the demo's four setpoints (chapter Fig. 11).

Stated tolerances, per step, after PID_HOLD_S of simulated time: |steady-state error| <= CONVERGED_BAND +
MODEL_BAND (absolute), overshoot <= 10 %, 10-90 % rise reached; and the steady-state error is the chapter's law's
own on an ideal velocity servo (an integrator) to within MODEL_BAND. That last one needs the law as it
is: the chapter's gains leave an integral overshoot of 0.03-0.06 rad after each hold, which a dead, or
wrongly clamped, integral would not, nor would a server that steps on a wrong dt.
"""
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from servo_server_scenarios import demo_setpoint_steps
from servo_test_support import ServoProbe
from tutorial_controller.lab.servo_experiment import (CONVERGED_BAND, PID_HOLD_S, PID_SETPOINTS, SETTLING_BAND,
                                                      SETTLING_MIN_BAND)
from tutorial_controller.pid import PidLaw
from tutorial_controller.dashboard.step_metrics import step_metrics

MODEL_BAND = 0.015   # rad
PERIOD = 0.01        # s: the server's ~rate 100 Hz


def ideal_servo_errors():
    """Steady-state error per step of the chapter's PidLaw driving an ideal velocity servo, step by step."""
    law, position, errors = PidLaw(), 0.0, []
    for setpoint in PID_SETPOINTS:
        law.reset(position)
        start, times, positions = position, [], []
        for k in range(int(round(PID_HOLD_S / PERIOD))):
            position += law.update(setpoint, position, PERIOD if k else 0.0) * PERIOD
            times.append(k * PERIOD)
            positions.append(position)
        m = step_metrics(times, positions, start, setpoint, SETTLING_BAND, SETTLING_MIN_BAND)
        errors.append(m['steady_state_error'])
    return errors


class Convergence(unittest.TestCase):
    def test_demo_setpoints_converge(self):
        probe = ServoProbe()
        measured = []

        def still_active(handle):
            self.assertEqual(probe.status(handle), GoalStatus.ACTIVE, handle.get_goal_status_text())

        def check_step(handle, setpoint, m):
            # the chapter's law itself leaves -0.063 rad after the 2.0 step (ideal_servo_errors), against a band
            # of 0.07; steps a loaded server skips move it by up to the model band
            self.assertLessEqual(abs(m['steady_state_error']), CONVERGED_BAND + MODEL_BAND,
                                 'step to %.2f: %r' % (setpoint, m))
            self.assertLessEqual(m['overshoot_pct'], 10.0, 'step to %.2f: %r' % (setpoint, m))
            self.assertIsNotNone(m['rise_time'], 'step to %.2f: %r' % (setpoint, m))
            measured.append(m['steady_state_error'])

        demo_setpoint_steps(self, probe, 'pid_control', lambda t: rospy.get_rostime().to_sec() >= t, 20,
                            check_step, 'step', check_held=still_active)
        model = ideal_servo_errors()
        for setpoint, got, want in zip(PID_SETPOINTS, measured, model):
            self.assertAlmostEqual(got, want, delta=MODEL_BAND, msg='step to %.2f: ss error %+.4f, the law on an '
                                   'ideal servo %+.4f (all: %r, model %r)' % (setpoint, got, want, measured, model))


if __name__ == '__main__':
    rospy.init_node('pid_convergence_test')
    rostest.rosrun('tutorial_controller', 'pid_convergence', Convergence)
