#!/usr/bin/env python3
"""servo_sim on wall time (no /use_sim_time), position mode, started away from zero: no /clock, wall stamps,
the target angle reached like a servo, the travel limit."""
import time

import rospy
import rostest

from servo_sim_support import SimTestCase, wait_until

INITIAL = 0.5


class PositionModeWallTime(SimTestCase):
    clock = False

    def test_1_no_clock_and_wall_stamps(self):
        self.assertFalse(rospy.get_param('/use_sim_time', False))
        published = dict(rospy.get_published_topics())
        self.assertNotIn('/clock', published)
        self.assertEqual(published.get('/sensor/encoder/servo'), 'sensor_msgs/JointState')
        received, stamp = self.probe.last()[:2]
        self.assertAlmostEqual(stamp, time.time(), delta=0.5)       # wall time, not a simulated 0-based one
        wall = time.monotonic()
        first = self.probe.last()[1]
        self.assertTrue(wait_until(lambda: self.probe.last()[1] >= first + 1.0, 5.0))
        self.assertAlmostEqual(time.monotonic() - wall, 1.0, delta=0.2)   # real time

    def test_2_starts_at_the_initial_position_and_holds_it(self):
        self.assertAlmostEqual(self.probe.last()[3][0], INITIAL, delta=1e-6)

    def test_3_a_target_angle_is_reached_like_a_servo(self):
        before = rospy.get_time()   # read before sending, so that a descheduled test cannot date it late
        self.probe.send(1.5)
        self.assertTrue(wait_until(lambda: self.probe.last()[1] >= before + 1.5, 5.0))
        readings = self.probe.encoder_between(before, before + 1.5)
        positions = [r[3][0] for r in readings]
        self.assertTrue(all(abs(r[4][0]) <= 6.0 + 1e-6 for r in readings))          # speed limit
        self.assertLessEqual(max(positions), 1.5 + 1e-6)                            # no overshoot
        self.assertAlmostEqual(positions[-1], 1.5, delta=0.01)
        t90 = next(r[1] for r in readings if r[3][0] >= INITIAL + 0.9 * (1.5 - INITIAL))
        self.assertTrue(0.15 <= t90 - before <= 0.6, t90 - before)   # ~0.3 s plus the command's wall latency

    def test_4_targets_beyond_the_travel_stop_at_the_limit(self):
        self.probe.send(-10.0)
        sent = rospy.get_time()
        self.assertTrue(wait_until(lambda: self.probe.last()[1] >= sent + 2.0, 5.0))
        self.assertAlmostEqual(self.probe.last()[3][0], -3.5, delta=0.01)


if __name__ == '__main__':
    rospy.init_node('servo_sim_position_test')
    rostest.rosrun('tutorial_controller', 'servo_sim_position', PositionModeWallTime)
