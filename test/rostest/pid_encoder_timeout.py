#!/usr/bin/env python3
"""Encoder faults: never heard at goal start -> ABORTED at once; silent for ~sensor_timeout (0.5 s)
while a goal runs -> ABORTED with a reason and a 0 (velocity) command; the server takes goals after."""
import time
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from servo_test_support import STATE_NAMES, EncoderRelay, ServoProbe, wait_until


class EncoderTimeout(unittest.TestCase):
    def test_never_heard_then_silent(self):
        probe = ServoProbe()
        relay = EncoderRelay()
        self.assertTrue(probe.wait_for_server())
        handle = probe.send(1.0)
        status, text, ok = probe.wait_terminal(handle, 10)
        self.assertEqual(status, GoalStatus.ABORTED, STATE_NAMES.get(status))
        self.assertIn('no reading of servo_joint on /sensor/encoder/servo yet', text)

        relay.mode = 'pass'
        self.assertTrue(wait_until(lambda: relay.last_sent is not None, 10))
        handle = probe.send(1.0)
        self.assertTrue(probe.wait_active(handle))
        self.assertTrue(probe.wait_settled_near(1.0, 0.7, 30), 'the goal does not move the servo')
        relay.mode = 'off'
        silent_since = relay.last_sent
        status, text, ok = probe.wait_terminal(handle, 20)
        aborted_at = rospy.get_rostime().to_sec()
        self.assertEqual(status, GoalStatus.ABORTED, '%s: %s' % (STATE_NAMES.get(status), text))
        self.assertIn('encoder silent', text)
        self.assertFalse(ok)
        # aborted ~sensor_timeout after the last reading: never before; after, within a margin for a
        # loaded machine (at 5x real time a 50 ms stall of the server is 0.25 s of simulated time)
        self.assertGreaterEqual(aborted_at - silent_since, 0.5)
        self.assertLess(aborted_at - silent_since, 0.5 + 0.5)
        self.assertTrue(wait_until(lambda: probe.commands[-1][2] == 0.0, 5), probe.commands[-3:])
        with probe.lock:
            late = [e for e in probe.errors if e[0] > silent_since + 0.5 + 0.25]
        self.assertFalse(late, 'commands computed from a stale reading: %r' % late[:3])

        relay.mode = 'pass'
        time.sleep(0.3)
        handle = probe.send(0.2)
        self.assertTrue(probe.wait_active(handle), 'the server no longer accepts goals')
        probe.cancel_all()


if __name__ == '__main__':
    rospy.init_node('pid_encoder_timeout_test')
    rostest.rosrun('tutorial_controller', 'pid_encoder_timeout', EncoderTimeout)
