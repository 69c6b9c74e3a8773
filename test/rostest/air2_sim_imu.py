#!/usr/bin/env python3
"""IMU statistics on the held robot match the noise params.

Over SAMPLE_S of sim time (about 1000 readings at 100 Hz), per axis: the sample standard deviation of the
gyro and of the accelerometer is within 10 % of ~imu_gyro_noise / ~imu_accel_noise (4.5 standard errors
of an estimated sigma with 1000 samples); the gyro mean is within 5 sigma/sqrt(N) of 0; the accelerometer
mean is gravity, +9.81 m/s^2 along body x (the front points up the vertical wall), within 0.05 m/s^2;
readings come at 100 Hz and their covariances say sigma^2.
"""
import unittest

import numpy as np
import rospy
import rostest

from air2_test_support import Air2Probe

SETTLE_S = 1.0
SAMPLE_S = 10.0


class ImuNoise(unittest.TestCase):
    def test_noise_matches_the_params(self):
        gyro_sigma = rospy.get_param('air2_sim/imu_gyro_noise')
        accel_sigma = rospy.get_param('air2_sim/imu_accel_noise')
        gravity = rospy.get_param('air2_sim/gravity')
        probe = Air2Probe()
        self.assertTrue(probe.wait_for_topics(series=('truth', 'imu')), 'the simulator publishes nothing')
        start = max(SETTLE_S, probe.sim_time())   # the simulator does not wait for this probe
        self.assertTrue(probe.wait_sim_time(start + SAMPLE_S, timeout=45), 'sim time stalled')
        samples = probe.between('imu', start, start + SAMPLE_S)
        n = len(samples)
        self.assertGreaterEqual(n, 0.99 * 100 * SAMPLE_S, 'only %d IMU readings in %g s' % (n, SAMPLE_S))
        stamps = np.array([s[0] for s in samples])
        np.testing.assert_allclose(np.diff(stamps), 0.01, atol=1e-6)
        gyro = np.array([s[1] for s in samples])
        accel = np.array([s[2] for s in samples])
        rospy.loginfo('IMU over %d readings: gyro std %s (param %g), accel std %s (param %g), accel mean %s',
                      n, gyro.std(axis=0, ddof=1), gyro_sigma, accel.std(axis=0, ddof=1), accel_sigma,
                      accel.mean(axis=0))
        np.testing.assert_allclose(gyro.std(axis=0, ddof=1), gyro_sigma, rtol=0.10)
        np.testing.assert_allclose(accel.std(axis=0, ddof=1), accel_sigma, rtol=0.10)
        np.testing.assert_allclose(gyro.mean(axis=0), 0.0, atol=5 * gyro_sigma / np.sqrt(n))
        np.testing.assert_allclose(accel.mean(axis=0), [gravity, 0.0, 0.0], atol=0.05)
        self.assertAlmostEqual(samples[0][3], gyro_sigma ** 2)
        self.assertAlmostEqual(samples[0][4], accel_sigma ** 2)


if __name__ == '__main__':
    rospy.init_node('air2_sim_imu_test')
    rostest.rosrun('tutorial_controller', 'air2_sim_imu', ImuNoise)
