#!/usr/bin/env python3
"""A simulator restart makes ROS time jump back: the goal that was running ends ABORTED with a reason and
the servo is left safe; the server stays visible to new clients (actionlib status goes on) and takes
new goals, which SimpleActionServer alone would drop as older than the goals before the jump. The PID's
integral starts from zero in the new world (carried over, it overshoots): the new goal's first command
is kp * error exactly (its first step neither integrates nor differentiates)."""
import time
import unittest

import actionlib
import rosnode
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from servo_test_support import STATE_NAMES, ServoProbe, wait_until
from tutorial_controller.msg import TutorialAction
from tutorial_controller.pid import CHAPTER_GAINS

KP = CHAPTER_GAINS['kp']


class TimeJump(unittest.TestCase):
    def test_sim_restart(self):
        probe = ServoProbe()
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        first = probe.send(1.0)
        self.assertTrue(probe.wait_active(first))
        self.assertTrue(wait_until(lambda: rospy.get_rostime().to_sec() > 3.0, 30))
        before = rospy.get_rostime().to_sec()

        rosnode.kill_nodes(['/servo_sim'])   # roslaunch respawns it, its clock from 0
        self.assertTrue(wait_until(lambda: 0 < rospy.get_rostime().to_sec() < before, 30), 'time never jumped back')
        status, text, ok = probe.wait_terminal(first, 20)
        self.assertEqual(status, GoalStatus.ABORTED, '%s: %s' % (STATE_NAMES.get(status), text))
        self.assertIn('ROS time jumped back', text)
        self.assertTrue(wait_until(lambda: probe.commands[-1][2] == 0.0, 5), probe.commands[-3:])

        fresh = actionlib.SimpleActionClient('pid_control', TutorialAction)
        self.assertTrue(wait_until(lambda: fresh.wait_for_server(rospy.Duration(0.1)), 20),
                        'a client started after the jump never sees the server')
        # readings from before the jump were dropped: a goal sent before the new simulator's first reading
        # reaches the server is rightly ABORTED "no reading ... yet"
        self.assertTrue(probe.wait_for_encoder(), 'no reading of the new simulator reached the server')
        sent = time.monotonic()
        second = probe.send(-0.5)
        self.assertTrue(probe.wait_active(second), STATE_NAMES.get(probe.status(second)))
        self.assertTrue(wait_until(lambda: any(e[2] == -0.5 for e in probe.samples_since(sent)), 10))
        first_error = next(e[4] for e in probe.samples_since(sent) if e[2] == -0.5)
        commands = [c[2] for c in probe.commands_since(sent)]
        self.assertTrue(any(abs(c - KP * first_error) < 1e-9 for c in commands),
                        'no first command kp * e = %r among %r: the integral carried over the restart'
                        % (KP * first_error, commands[:5]))
        self.assertTrue(probe.wait_settled_near(-0.5, 0.05, 40), 'the goal after the jump does not converge')
        self.assertEqual(probe.status(second), GoalStatus.ACTIVE)
        probe.cancel_all()


if __name__ == '__main__':
    rospy.init_node('pid_time_jump_test')
    rostest.rosrun('tutorial_controller', 'pid_time_jump', TimeJump)
