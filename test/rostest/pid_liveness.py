#!/usr/bin/env python3
"""Liveness on the wall clock: the simulator is killed (SIGKILL) mid-goal; its /clock stops, so
no ROS-time timeout can fire. The goal ends ABORTED with the liveness reason within ~liveness_timeout
(2 s) wall seconds, as the server measured it (the "for N wall s" of its reason), and the safe command
(velocity 0) is the last command sent."""
import os
import signal
import time
import unittest
import xmlrpc.client

import rosgraph
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from servo_test_support import STATE_NAMES, ServoProbe, wait_until

LIVENESS_TIMEOUT = 2.0
POLL = 0.1   # the server's liveness check period while ROS time stands still


class Liveness(unittest.TestCase):
    def test_simulator_killed(self):
        probe = ServoProbe()
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        handle = probe.send(1.0)
        self.assertTrue(probe.wait_active(handle))
        self.assertTrue(probe.wait_settled_near(1.0, 0.8, 30), 'the goal does not move the servo')
        code, _, pid = xmlrpc.client.ServerProxy(rosgraph.Master(rospy.get_name()).lookupNode('/servo_sim')) \
            .getPid(rospy.get_name())
        self.assertEqual(code, 1)
        os.kill(pid, signal.SIGKILL)
        killed = time.monotonic()
        status, text, ok = probe.wait_terminal(handle, 30)
        ended = time.monotonic() - killed
        print('simulator killed: goal %s after %.2f wall s at the test: %s' % (STATE_NAMES.get(status), ended, text))
        self.assertEqual(status, GoalStatus.ABORTED, '%s: %s' % (STATE_NAMES.get(status), text))
        self.assertIn('liveness_timeout', text)
        measured = float(text.split(' for ')[1].split(' wall s')[0])
        self.assertGreaterEqual(measured, LIVENESS_TIMEOUT)
        self.assertLessEqual(measured, LIVENESS_TIMEOUT + POLL + 0.5)   # 0.5 s: a loaded machine's stall
        self.assertGreaterEqual(ended, LIVENESS_TIMEOUT - 0.3)          # not before (the last progress
        self.assertTrue(wait_until(lambda: probe.commands[-1][2] == 0.0, 5), probe.commands[-3:])   # < kill)


if __name__ == '__main__':
    rospy.init_node('pid_liveness_test')
    rostest.rosrun('tutorial_controller', 'pid_liveness', Liveness)
