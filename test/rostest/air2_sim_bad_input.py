#!/usr/bin/env python3
"""The simulator under bad commands: it keeps running and leaves the actuators safe.

* NaN and inf wheel speeds and steering angles are ignored: the wheels stay held (|speed| < 0.05 rad/s)
  and the servos where they were (within 0.01 rad).
* A steering angle beyond the servo's range (3 rad) is clipped to the URDF's limit (1.5708 rad).
* A wheel driven at 2 rad/s whose command then stops is stopped and held within ~command_timeout
  (0.5 s here) plus 0.5 s, and the robot stays put afterwards (< 5 mm in 2 s).
"""
import math
import unittest

import numpy as np
import rospy
import rostest

from air2_test_support import Air2Probe
from tutorial_controller.air2.kinematics import STEER_JOINTS, WHEEL_JOINTS


class BadInput(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.probe = Air2Probe()
        assert cls.probe.wait_for_topics(series=('truth', 'joints')), 'the simulator publishes nothing'
        assert cls.probe.wait_sim_time(1.0, timeout=30), 'sim time stalled'
        cls.timeout = rospy.get_param('air2_sim/command_timeout')

    def joints_at_end(self):
        sample = self.probe.latest('joints')
        steering = [self.probe.joint(sample, n)[0] for n in STEER_JOINTS]
        speeds = [self.probe.joint(sample, n)[1] for n in WHEEL_JOINTS]
        return np.array(steering), np.array(speeds)

    def test_1_non_finite_commands_are_ignored(self):
        for bad in (float('nan'), float('inf'), -float('inf')):
            self.assertIsNotNone(self.probe.hold_command([bad] * 4, [bad] * 4, 0.5, timeout=20))
        steering, speeds = self.joints_at_end()
        np.testing.assert_allclose(steering, 0.0, atol=0.01)
        self.assertLess(np.abs(speeds).max(), 0.05)

    def test_2_steering_beyond_the_range_is_clipped(self):
        self.assertIsNotNone(self.probe.hold_command([3.0, -3.0, 3.0, -3.0], [0.0] * 4, 2.0, timeout=20))
        steering, _ = self.joints_at_end()
        np.testing.assert_allclose(np.abs(steering), 1.5708, atol=0.01)
        self.assertIsNotNone(self.probe.hold_command([0.0] * 4, [0.0] * 4, 1.5, timeout=20))

    def test_3_stale_wheel_commands_stop_the_wheels(self):
        window = self.probe.hold_command([0.0] * 4, [2.0] * 4, 1.0, timeout=20)
        self.assertIsNotNone(window)
        _, speeds = self.joints_at_end()
        self.assertGreater(speeds.min(), 1.5, 'the wheels did not drive: %s' % speeds)
        stop_by = window[1] + self.timeout + 0.5
        self.assertTrue(self.probe.wait_sim_time(stop_by + 2.0, timeout=20))
        late = self.probe.between('joints', stop_by, stop_by + 2.0)
        self.assertTrue(late)
        worst = max(abs(self.probe.joint(s, n)[1]) for s in late for n in WHEEL_JOINTS)
        self.assertLess(worst, 0.05, 'a wheel still turns at %.3f rad/s' % worst)
        truth = self.probe.between('truth', stop_by, stop_by + 2.0)
        moved = np.linalg.norm(truth[-1][1] - truth[0][1])
        self.assertLess(moved, 0.005, 'moved %.4f m after the stop' % moved)
        self.assertFalse(math.isnan(moved))


if __name__ == '__main__':
    rospy.init_node('air2_sim_bad_input_test')
    rostest.rosrun('tutorial_controller', 'air2_sim_bad_input', BadInput)
