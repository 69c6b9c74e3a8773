#!/usr/bin/env python3
"""The server never leaves a goal active when it shuts down: killing it mid-goal ends the goal ABORTED
with a reason, and its last command leaves the servo at rest."""
import time
import unittest

import rosnode
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from servo_test_support import STATE_NAMES, ServoProbe, wait_until


class Shutdown(unittest.TestCase):
    def test_shutdown_mid_goal(self):
        probe = ServoProbe()
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        handle = probe.send(1.0)
        self.assertTrue(probe.wait_active(handle))
        self.assertTrue(probe.wait_settled_near(1.0, 0.05, 30), 'the goal does not bring the servo to 1 rad')
        killed = time.monotonic()
        rosnode.kill_nodes(['/TutorialServer'])
        status, text, ok = probe.wait_terminal(handle, 10)
        self.assertEqual(status, GoalStatus.ABORTED, '%s: %s' % (STATE_NAMES.get(status), text))
        self.assertIn('server shutting down', text)
        self.assertFalse(ok)
        self.assertTrue(wait_until(lambda: probe.commands_since(killed) and probe.commands[-1][2] == 0.0, 5),
                        probe.commands[-3:])


if __name__ == '__main__':
    rospy.init_node('pid_shutdown_test')
    rostest.rosrun('tutorial_controller', 'pid_shutdown', Shutdown)
