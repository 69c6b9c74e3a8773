#!/usr/bin/env python3
"""Malformed JointStates (no names, another joint, no position, NaN, inf) are ignored: alone they leave
the server with no reading (a goal aborts, saying so); mixed with good ones they change nothing.

The server's own warning on /rosout is the evidence that the malformed readings reached it before the
goal: without it, the abort "no reading" would also pass for a server that never heard anything."""
import math
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from servo_test_support import STATE_NAMES, EncoderRelay, LogWatch, ServoProbe

SERVER = '/TutorialServer'
SENSOR_TIMEOUT = 0.5   # the server's default ~sensor_timeout


class MalformedEncoder(unittest.TestCase):
    def test_malformed_readings_are_ignored(self):
        probe = ServoProbe()
        relay = EncoderRelay()
        log = LogWatch()
        self.assertTrue(probe.wait_for_server() and log.wait_connected(SERVER))
        relay.mode = 'malformed'
        self.assertTrue(log.wait_said(SERVER, 'ignored', 20), 'the server never said it ignored a reading')
        handle = probe.send(0.5)
        status, text, ok = probe.wait_terminal(handle, 10)
        self.assertEqual(status, GoalStatus.ABORTED, STATE_NAMES.get(status))
        self.assertIn('no reading of servo_joint', text)
        self.assertFalse(ok)

        self.assertTrue(relay.pass_readings())
        relay.mode = 'mixed'
        handle, why = probe.settle_relayed(relay, 0.5, SENSOR_TIMEOUT)
        self.assertIsNotNone(handle, 'good readings among bad ones do not drive the servo: %s' % why)
        with probe.lock:
            self.assertTrue(all(math.isfinite(e[3]) for e in probe.errors))
        self.assertEqual(probe.status(handle), GoalStatus.ACTIVE)
        probe.cancel_all()


if __name__ == '__main__':
    rospy.init_node('pid_encoder_malformed_test')
    rostest.rosrun('tutorial_controller', 'pid_encoder_malformed', MalformedEncoder)
