#!/usr/bin/env python3
"""servo_sim on sim time, velocity mode: /clock, the encoder's rate and stamps, commands, bad commands."""
import math

import rospy
import rostest
from rosgraph_msgs.msg import Clock

from servo_sim_support import SimTestCase, wait_until

ENCODER_RATE = 100.0
CLOCK_RATE = 1000.0


class VelocityMode(SimTestCase):
    def test_1_a_late_subscriber_gets_the_clock_at_once(self):
        msg = rospy.wait_for_message("/clock", Clock, timeout=5.0)
        self.assertGreater(msg.clock.to_sec(), 0.0)

    def test_2_clock_advances_at_its_rate(self):
        start = rospy.get_time()
        self.assertTrue(wait_until(lambda: rospy.get_time() >= start + 2.0, 10.0), 'simulated time stalled')
        with self.probe.lock:
            # on the 1 ms grid in whole ms: float bounds would count a tick at either end by rounding
            first_ms = int(round(start * 1000)) + 500
            ticks = [t for t in self.probe.clock if first_ms <= int(round(t * 1000)) < first_ms + 1000]
        # every 1 ms step published, none lost: the probe's /clock connection drops nothing
        self.assertEqual(len(ticks), CLOCK_RATE)
        steps = [int(round((b - a) * 1e6)) for a, b in zip(ticks, ticks[1:])]
        self.assertEqual(set(steps), {1000}, 'clock not on the 1 ms grid')
        self.assertLess(rospy.get_time() - start, 2.0 + 1.0)      # it stays near what was asked, not AFAP

    def test_3_encoder_rate_and_message_in_sim_time(self):
        start = rospy.get_time()
        self.assertTrue(self.probe.wait_stamp(start + 2.0))
        readings = self.probe.encoder_between(start + 0.505, start + 1.505)   # off the 10 ms grid
        self.assertEqual(len(readings), int(ENCODER_RATE))          # exactly one every 10 ms, none lost
        stamps = [r[1] for r in readings]
        self.assertTrue(all(abs(b - a - 0.01) < 1e-6 for a, b in zip(stamps, stamps[1:])))
        for received, stamp, name, position, velocity in readings:
            self.assertEqual(name, ['servo_joint'])
            self.assertEqual((len(position), len(velocity)), (1, 1))
            self.assertTrue(math.isfinite(position[0]) and math.isfinite(velocity[0]))
        # fresh (sampled when published): a stale reading cannot be heard before its age has passed, so the
        # promptest of the 100 shows it; the median would hold this test's own lag too
        lags = sorted(r[0] - r[1] for r in readings)
        self.assertLess(lags[0], 0.005, lags[:5])

    def test_4_a_speed_command_moves_the_joint(self):
        self.probe.send(1.5)
        sent = rospy.get_time()
        self.assertTrue(self.probe.wait_stamp(sent + 1.5))
        moving = self.probe.encoder_between(sent + 0.3, sent + 1.3)
        speeds = [r[4][0] for r in moving]
        self.assertTrue(all(abs(v - 1.5) < 1e-3 for v in speeds), speeds[:5])
        travel = moving[-1][3][0] - moving[0][3][0]
        self.assertAlmostEqual(travel / (moving[-1][1] - moving[0][1]), 1.5, delta=0.01)
        self.probe.send(-20.0)                                    # beyond the 6 rad/s limit
        sent = rospy.get_time()
        self.assertTrue(self.probe.wait_stamp(sent + 0.5))
        self.assertAlmostEqual(self.probe.last()[4][0], -6.0, delta=1e-3)
        self.probe.send(0.0)
        sent = rospy.get_time()
        self.assertTrue(self.probe.wait_stamp(sent + 0.3))
        self.assertAlmostEqual(self.probe.last()[4][0], 0.0, delta=1e-3)

    def test_5_non_finite_commands_are_ignored_and_the_node_lives_on(self):
        self.probe.send(0.5)
        sent = rospy.get_time()
        self.assertTrue(self.probe.wait_stamp(sent + 0.3))
        for bad in (float('nan'), float('inf'), -float('inf')):
            self.probe.send(bad)
        sent = rospy.get_time()
        self.assertTrue(self.probe.wait_stamp(sent + 0.5), 'the simulator stopped publishing')
        readings = self.probe.encoder_between(sent, sent + 0.5)
        self.assertTrue(readings)
        self.assertTrue(all(abs(r[4][0] - 0.5) < 1e-3 for r in readings))
        self.assertTrue(all(math.isfinite(r[3][0]) for r in readings))
        self.probe.send(0.0)


if __name__ == '__main__':
    rospy.init_node('servo_sim_velocity_test')
    rostest.rosrun('tutorial_controller', 'servo_sim_velocity', VelocityMode)
