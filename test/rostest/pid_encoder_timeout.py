#!/usr/bin/env python3
"""Encoder faults: never heard at goal start -> ABORTED at once; silent for ~sensor_timeout (0.5 s)
while a goal runs -> ABORTED with a reason and a 0 (velocity) command; the server takes goals after.

Timing is the server's own: the silence it measured (its abort text), its result stamp, its step stamps."""
import re
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from servo_test_support import STATE_NAMES, EncoderRelay, ServoProbe, wait_until

SENSOR_TIMEOUT = 0.5   # the server's default ~sensor_timeout
LATE = 2.5             # s of simulated time past it: a loaded machine's margin (at 5x, 0.5 s wall)


class EncoderTimeout(unittest.TestCase):
    def test_never_heard_then_silent(self):
        probe = ServoProbe()
        relay = EncoderRelay()
        self.assertTrue(probe.wait_for_server())
        handle = probe.send(1.0)
        status, text, ok = probe.wait_terminal(handle, 10)
        self.assertEqual(status, GoalStatus.ABORTED, STATE_NAMES.get(status))
        self.assertIn('no reading of servo_joint on /sensor/encoder/servo yet', text)

        self.assertTrue(relay.pass_readings())
        handle, why = probe.settle_relayed(relay, 1.0, SENSOR_TIMEOUT)
        self.assertIsNotNone(handle, why)
        relay.mode = 'off'
        status, text, ok = probe.wait_terminal(handle, 20)
        self.assertEqual(status, GoalStatus.ABORTED, '%s: %s' % (STATE_NAMES.get(status), text))
        self.assertFalse(ok)
        silence = re.search(r'encoder silent for ([0-9.]+) s', text)
        self.assertIsNotNone(silence, text)
        # never before ~sensor_timeout; after it, within a margin for a stalled server (the server aborts
        # on silence > the timeout and prints it to the millisecond: 0.5002 s reads "0.500")
        self.assertGreaterEqual(float(silence.group(1)), SENSOR_TIMEOUT)
        self.assertLess(float(silence.group(1)), SENSOR_TIMEOUT + LATE)
        ended = probe.ended_at(handle)
        self.assertTrue(probe.wait_quiet(ended))
        self.assertEqual(probe.steps_after(ended), [], 'the server kept stepping on a stale reading')
        # one stop per abort (the first goal's, any retried one's and this one's), the stop the last command
        aborts = 2 + probe.relay_retries
        self.assertTrue(wait_until(lambda: probe.safe_commands() == aborts, 5), '%d safe commands, %d expected: '
                        '%r' % (probe.safe_commands(), aborts, probe.commands[-3:]))
        self.assertEqual(probe.commands[-1][2], 0.0)

        self.assertTrue(relay.pass_readings())
        handle, why = probe.settle_relayed(relay, 0.2, SENSOR_TIMEOUT)
        self.assertIsNotNone(handle, 'the server does not run goals again: %s' % why)
        probe.cancel_all()


if __name__ == '__main__':
    rospy.init_node('pid_encoder_timeout_test')
    rostest.rosrun('tutorial_controller', 'pid_encoder_timeout', EncoderTimeout)
