#!/usr/bin/env python3
"""FuzzyServer bad goals: non-finite and outside ~position_limits are ABORTED with a reason and never
run through the fuzzy law; NaN on /cmd_pos makes FuzzyClient send nothing; the server goes on."""
import math
import time
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from std_msgs.msg import Float64

from servo_test_support import STATE_NAMES, ServoProbe, wait_until
from tutorial_controller.msg import FuzzyControlAction, FuzzyControlActionGoal, FuzzyControlGoal


class BadInput(unittest.TestCase):
    def test_bad_goals_abort_and_the_server_goes_on(self):
        probe = ServoProbe('fuzzy_control', FuzzyControlAction, FuzzyControlGoal)
        goals_seen = []
        rospy.Subscriber('/fuzzy_control/goal', FuzzyControlActionGoal, lambda m: goals_seen.append(m.goal.position))
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        for position, reason in ((float('nan'), 'not a finite number'), (float('-inf'), 'not a finite number'),
                                 (4.0, 'outside ~position_limits')):
            handle = probe.send(position)
            status, text, ok = probe.wait_terminal(handle, 10)
            self.assertEqual(status, GoalStatus.ABORTED, STATE_NAMES.get(status))
            self.assertFalse(ok)
            self.assertIn(reason, text)
        with probe.lock:
            self.assertFalse(probe.errors, 'a bad goal reached the control loop: %r' % probe.errors[:3])
            # Position mode: an abort's safe command holds the measured angle (the servo starts at 0).
            self.assertTrue(all(abs(c[2]) < 1e-3 for c in probe.commands), probe.commands)

        self.assertTrue(wait_until(lambda: probe.cmd_pos.get_num_connections() > 0, 30))
        self.assertTrue(wait_until(lambda: len(goals_seen) == 3, 5), goals_seen)
        probe.cmd_pos.publish(Float64(float('nan')))
        time.sleep(1.0)
        self.assertEqual(len(goals_seen), 3, 'FuzzyClient forwarded a NaN setpoint')
        probe.cmd_pos.publish(Float64(0.6))
        self.assertTrue(wait_until(lambda: len(goals_seen) == 4, 10), 'FuzzyClient stopped forwarding goals')
        self.assertTrue(probe.wait_settled_near(0.6, 0.02, 30), 'the server did not run the good goal')
        with probe.lock:
            self.assertTrue(all(math.isfinite(c[2]) for c in probe.commands))


if __name__ == '__main__':
    rospy.init_node('fuzzy_bad_input_test')
    rostest.rosrun('tutorial_controller', 'fuzzy_bad_input', BadInput)
