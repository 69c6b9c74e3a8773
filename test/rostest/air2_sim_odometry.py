#!/usr/bin/env python3
"""Open-loop commands move AIR-2, and the encoder odometry agrees with the ground truth.

Two motions on the vertical wall, each commanded through the inverse kinematics and held DRIVE_S of sim
time after the wheels are steered (wheels held while steering): a diagonal climb (x_dot 0.08, y_dot
0.04 m/s) and a turn on the spot (theta_dot 0.1 rad/s). Stated tolerances over each drive, after
SPIN_UP_S: the odometry's twist (odom) and the ground truth's (ground_truth/odom), paired by stamp, differ
in the mean by at most 2 % of the commanded speed plus 1 mm/s (0.005 rad/s for theta_dot); the robot
really moved (it covered >= 80 % of the commanded distance); the dead-reckoned displacement matches the
ground truth's path along the tank within 3 % + 5 mm.
"""
import math
import os
import signal
import time
import unittest

import numpy as np
import rospy
import rostest

from air2_test_support import Air2Probe
from rostest_support import node_pid, wait_until
from tutorial_controller.air2.kinematics import CrossKinematics

STEER_S = 1.5
SPIN_UP_S = 1.0
DRIVE_S = 8.0
PAUSE_S = 0.5   # wall s: at 10x real time 250 readings wait in the odometry node's socket when it resumes


class OpenLoop(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.probe = Air2Probe()
        sim = 'air2_sim/'
        cls.kin = CrossKinematics(rospy.get_param(sim + 'half_span'), rospy.get_param(sim + 'wheel_radius'))
        cls.surface = rospy.get_param(sim + 'tank_radius') + rospy.get_param(sim + 'wheel_radius')
        assert cls.probe.wait_for_topics(), 'the simulator publishes nothing'
        assert cls.probe.wait_sim_time(1.0, timeout=30), 'sim time stalled'

    def drive(self, xi):
        """Steers (wheels held), drives for DRIVE_S, stops; returns the sim-time window of the drive."""
        steering, speeds = self.kin.inverse(*xi)
        self.assertIsNotNone(self.probe.hold_command(steering, [0.0] * 4, STEER_S, timeout=30))
        window = self.probe.hold_command(steering, speeds, DRIVE_S, timeout=60)
        self.assertIsNotNone(window, 'sim time stalled while driving')
        self.probe.hold_command(steering, [0.0] * 4, 0.5, timeout=30)
        return window

    def paired_twists(self, start, end):
        truth = {round(s[0], 6): s[2] for s in self.probe.between('truth', start, end)}
        pairs = [(s[2], truth[round(s[0], 6)]) for s in self.probe.between('odom', start, end)
                 if round(s[0], 6) in truth]
        self.assertGreater(len(pairs), 0.9 * 50 * (end - start),
                           '%d odom and %d ground-truth readings from %.2f to %.2f s pair in %d'
                           % (len(self.probe.between('odom', start, end)), len(truth), start, end, len(pairs)))
        odom = np.array([p[0] for p in pairs])
        truth = np.array([[p[1][0], p[1][1], p[1][5]] for p in pairs])
        return odom, truth

    def test_1_diagonal_climb(self):
        xi = (0.08, 0.04, 0.0)
        start, end = self.drive(xi)
        odom, truth = self.paired_twists(start + SPIN_UP_S, end)
        speed = math.hypot(xi[0], xi[1])
        error = np.abs(odom.mean(axis=0) - truth.mean(axis=0))
        rospy.loginfo('climb: odom mean %s, truth mean %s (m/s, m/s, rad/s)', odom.mean(axis=0), truth.mean(axis=0))
        self.assertLessEqual(error[0], 0.02 * speed + 0.001)
        self.assertLessEqual(error[1], 0.02 * speed + 0.001)
        self.assertLessEqual(error[2], 0.005)
        # displacement: dead reckoning against the arc along the tank between the ground-truth positions
        o0, o1 = (self.probe.nearest('odom', t)[1] for t in (start, end))
        p0, p1 = (self.probe.nearest('truth', t)[1] for t in (start, end))
        arc = self.surface * math.acos(np.clip(np.dot(p0, p1) / np.linalg.norm(p0) / np.linalg.norm(p1), -1, 1))
        dead_reckoned = math.hypot(o1[0] - o0[0], o1[1] - o0[1])
        rospy.loginfo('climb: %.4f m along the tank, %.4f m dead-reckoned, commanded %.4f m', arc, dead_reckoned,
                      speed * DRIVE_S)
        self.assertGreaterEqual(arc, 0.8 * speed * DRIVE_S, 'the robot hardly moved')
        self.assertLessEqual(abs(dead_reckoned - arc), 0.03 * arc + 0.005)
        self.assertGreater(p1[2] - p0[2], 0.5 * xi[0] * DRIVE_S, 'it did not climb')

    def test_2_turn_on_the_spot(self):
        xi = (0.0, 0.0, 0.1)
        start, end = self.drive(xi)
        odom, truth = self.paired_twists(start + SPIN_UP_S, end)
        rospy.loginfo('turn: odom mean %s, truth mean %s', odom.mean(axis=0), truth.mean(axis=0))
        self.assertGreaterEqual(truth[:, 2].mean(), 0.8 * xi[2], 'the robot hardly turned')
        self.assertLessEqual(abs(odom[:, 2].mean() - truth[:, 2].mean()), 0.02 * xi[2] + 0.005)
        self.assertLessEqual(np.abs(odom[:, :2].mean(axis=0) - truth[:, :2].mean(axis=0)).max(), 0.003)

    def test_3_a_stopped_odometry_node_loses_no_reading(self):
        # stopped as a starved process is (SIGSTOP), then resumed: every reading the simulator published
        # meanwhile is still integrated and published with its stamp (with rospy's 100-reading queue, the
        # first read after the pause would keep only the last 100 of the readings it brings)
        pid = node_pid(rospy.resolve_name('air2_odometry'))
        self.assertTrue(wait_until(lambda: self.probe.latest('odom') is not None, 30))
        before = self.probe.latest('joints')[0]
        os.kill(pid, signal.SIGSTOP)
        try:
            time.sleep(PAUSE_S)
        finally:
            os.kill(pid, signal.SIGCONT)
        resumed = self.probe.latest('joints')[0]
        self.assertTrue(wait_until(lambda: self.probe.latest('odom')[0] >= resumed + 0.5, 30),
                        'the odometry stopped')
        readings = [s[0] for s in self.probe.between('joints', before, resumed + 0.5)]
        odom = set(round(s[0], 6) for s in self.probe.between('odom', before, resumed + 0.5))
        lost = [t for t in readings if round(t, 6) not in odom]
        rospy.loginfo('paused %.1f wall s: %d readings from %.2f to %.2f s, %d without odometry',
                      PAUSE_S, len(readings), before, resumed + 0.5, len(lost))
        self.assertGreater(resumed - before, 0.5, "the simulator did not run meanwhile")
        self.assertEqual(len(lost), 0, '%d of %d readings without odometry, from %.2f s on'
                         % (len(lost), len(readings), lost[0] if lost else 0.0))


if __name__ == '__main__':
    rospy.init_node('air2_sim_odometry_test')
    rostest.rosrun('tutorial_controller', 'air2_sim_odometry', OpenLoop)
