#!/usr/bin/env python3
"""Bad goals: a non-finite goal and one outside ~position_limits are ABORTED with a reason and never
commanded; NaN on /cmd_pos makes TutorialClient log an error and send nothing; the server goes on."""
import math
import time
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from std_msgs.msg import Float64

from servo_test_support import STATE_NAMES, ServoProbe, wait_until
from tutorial_controller.msg import TutorialActionGoal


class BadGoal(unittest.TestCase):
    def test_bad_goals_abort_and_the_server_goes_on(self):
        probe = ServoProbe()
        goals_seen = []
        rospy.Subscriber('/pid_control/goal', TutorialActionGoal, lambda m: goals_seen.append(m.goal.position))
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        for position, reason in ((float('nan'), 'not a finite number'), (float('inf'), 'not a finite number'),
                                 (4.0, 'outside ~position_limits')):
            handle = probe.send(position)
            status, text, ok = probe.wait_terminal(handle, 10)
            self.assertEqual(status, GoalStatus.ABORTED, STATE_NAMES.get(status))
            self.assertFalse(ok)
            self.assertIn(reason, text)
        with probe.lock:
            self.assertFalse([e for e in probe.errors if not math.isfinite(e[2]) or e[2] == 4.0])
            self.assertTrue(all(c[2] == 0.0 for c in probe.commands), 'only safe commands so far')

        # NaN through the chapter's client: nothing reaches the server.
        self.assertTrue(wait_until(lambda: probe.cmd_pos.get_num_connections() > 0, 30))
        self.assertTrue(wait_until(lambda: len(goals_seen) == 3, 5), goals_seen)
        probe.cmd_pos.publish(Float64(float('nan')))
        time.sleep(1.0)
        self.assertEqual(len(goals_seen), 3, 'the client forwarded a NaN setpoint')
        probe.cmd_pos.publish(Float64(0.6))
        self.assertTrue(wait_until(lambda: len(goals_seen) == 4, 10), 'the client stopped forwarding goals')
        self.assertTrue(probe.wait_settled_near(0.6, 0.05, 30), 'the server did not run the good goal')


if __name__ == '__main__':
    rospy.init_node('pid_bad_goal_test')
    rostest.rosrun('tutorial_controller', 'pid_bad_goal', BadGoal)
