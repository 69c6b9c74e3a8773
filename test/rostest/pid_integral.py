#!/usr/bin/env python3
"""The PID's integral term does its job: against a constant disturbance on the servo (servo_sim's
~command_bias -0.3 rad/s, a load turning the horn back) the error settles within an absolute band of
0.02 rad. A proportional law alone keeps bias / kp = 0.2 rad there (10 times the band), so a dead or
wrong integral fails here; on the undisturbed velocity servo (an integrator) even P alone converges.

ki 1.0 (the chapter's 0.1 would need ~40 s of simulated time for the same band; the law is the same)."""
import unittest

import rospy
import rostest

from servo_test_support import ServoProbe, goal_id, wait_until

SETPOINT = 1.0
HOLD_S = 10.0      # simulated s
TAIL_S = 2.0       # the last s of the hold ...
BAND = 0.02        # ... all within this, rad


class Integral(unittest.TestCase):
    def test_integral_removes_a_constant_disturbance(self):
        probe = ServoProbe()
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        start = rospy.get_rostime().to_sec()
        handle = probe.send(SETPOINT)
        self.assertTrue(probe.wait_active(handle))
        # judged on the server's own steps (its per-step feedback: stamp and position), not on when this
        # test heard /control/error: under load those arrivals bunch up and lag
        key = goal_id(handle)

        def held():
            with probe.lock:
                return any(s[0] == key and s[1] >= start + HOLD_S for s in probe.steps)
        self.assertTrue(wait_until(held, 30), 'the server did not step to %g s of the hold' % HOLD_S)
        with probe.lock:
            tail = [s for s in probe.steps if s[0] == key and start + HOLD_S - TAIL_S <= s[1] <= start + HOLD_S]
        self.assertGreater(len(tail), 50, 'too few control steps in the last %g s: %d' % (TAIL_S, len(tail)))
        worst = max(abs(SETPOINT - s[2]) for s in tail)
        self.assertLessEqual(worst, BAND, 'error up to %.4f rad in the last %g s of the hold' % (worst, TAIL_S))
        probe.cancel_all()


if __name__ == '__main__':
    rospy.init_node('pid_integral_test')
    rostest.rosrun('tutorial_controller', 'pid_integral', Integral)
