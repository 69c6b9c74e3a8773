#!/usr/bin/env python3
"""servo_sim's encoder model on sim time: ~encoder_rate, ~encoder_delay and ~encoder_noise have the effect
asked (the launch file sets 50 Hz, 50 ms, 0.01 rad)."""
import math

import rospy
import rostest

from servo_sim_support import SimTestCase, wait_until

RATE, DELAY, NOISE = 50.0, 0.05, 0.01


class EncoderModel(SimTestCase):
    clock = False

    def test_1_rate_in_sim_time(self):
        start = rospy.get_time()
        self.assertTrue(self.probe.wait_stamp(start + 2.0))
        # a window of one second that starts on a reading and ends half a period before the 51st
        first = self.probe.encoder_between(start + 0.5, start + 2.0)[0][1]
        stamps = [r[1] for r in self.probe.encoder_between(first, first + 1.0 - 0.5 / RATE)]
        # every reading on the 1/RATE grid, and the window holds RATE of them; under both cores' load the
        # probe can miss one, so up to two missed are allowed: a wrong rate still fails
        # (on the grid but 100 or 25 a second, or off the grid)
        self.assertTrue(all(abs(round((b - a) * RATE) - (b - a) * RATE) < 1e-4 and round((b - a) * RATE) >= 1
                            for a, b in zip(stamps, stamps[1:])), stamps)
        self.assertLessEqual(len(stamps), int(RATE))
        self.assertGreaterEqual(len(stamps), int(RATE) - 2)

    def test_2_readings_arrive_delay_after_they_were_sampled(self):
        start = rospy.get_time()
        self.assertTrue(self.probe.wait_stamp(start + 2.0))
        lags = sorted(r[0] - r[1] for r in self.probe.encoder_between(start, start + 2.0))
        self.assertAlmostEqual(lags[len(lags) // 2], DELAY, delta=0.005)

    def test_3_noise_std_within_20_percent_at_rest(self):
        start = rospy.get_time()
        n = 400
        self.assertTrue(self.probe.wait_stamp(start + (n + 1) / RATE, 30.0))
        positions = [r[3][0] for r in self.probe.encoder_between(start, start + n / RATE)]
        self.assertGreaterEqual(len(positions), n - 1)
        mean = sum(positions) / len(positions)
        std = math.sqrt(sum((p - mean) ** 2 for p in positions) / (len(positions) - 1))
        self.assertAlmostEqual(mean, 0.0, delta=3 * NOISE / math.sqrt(len(positions)) + 1e-3)
        self.assertTrue(0.8 * NOISE <= std <= 1.2 * NOISE, std)
        # the velocity is the model's, noise-free
        self.assertTrue(all(r[4][0] == 0.0 for r in self.probe.encoder_between(start, start + n / RATE)))

    def test_4_a_command_shows_up_delay_later(self):
        # the clock read before sending: read after, a test thread descheduled in between (0.1 wall s is
        # 0.5 s here) dates the command after readings that already show it
        before = rospy.get_time()
        self.probe.send(2.0)
        self.assertTrue(wait_until(lambda: self.probe.last()[4][0] > 1.0, 10.0), 'the joint never moved')
        with self.probe.lock:
            first = next(r for r in self.probe.encoder if r[0] >= before and r[4][0] > 1.0)
        # it was sampled after the command was sent, and test_2 shows readings arrive DELAY after their
        # sampling: together, the command shows up DELAY later. Judged on the reading's own stamp only: the
        # time this test hears one reading is its clock's, which lags the simulator's (it can hear a reading
        # at a time before the reading's own stamp), so the clock read before sending is no later than the
        # simulator's when the command left
        self.assertGreaterEqual(first[1], before)
        self.probe.send(0.0)


if __name__ == '__main__':
    rospy.init_node('servo_sim_encoder_test')
    rostest.rosrun('tutorial_controller', 'servo_sim_encoder', EncoderModel)
