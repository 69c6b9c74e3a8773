#!/usr/bin/env python3
"""air2_control across a simulator restart (ROS time jumps back): the goal that was driving ends ABORTED
with the jump as its reason and the wheels are commanded to 0; the server stays visible to new clients and
a new goal on the new clock is taken, starts from the new world's steering and drives the robot."""
import unittest

import actionlib
import rosnode
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from air2_control_support import STATE_NAMES, Air2ControlProbe, wait_until
from tutorial_controller.air2.kinematics import WHEELS
from tutorial_controller.msg import MotionControlAction

SPEED = 0.05   # m/s forward


class Air2TimeJump(unittest.TestCase):
    def last_wheel_commands(self, probe):
        with probe.lock:
            last = {}
            for _, index, value in probe.wheel_commands:
                last[index] = value
        return [last.get(i) for i in range(len(WHEELS))]

    def test_sim_restart(self):
        probe = Air2ControlProbe()
        self.assertTrue(probe.wait_ready(), 'no server or no sensors')
        first = probe.send(SPEED, 0.0, 0.0)
        self.assertTrue(probe.wait_phase(first, 'driving', 20), 'x_dot never drives')
        self.assertTrue(probe.hold(1.0))
        # waited for, not sampled: this node may hear the commands later than the feedback, so the last
        # wheel command it has heard can still be short of the goal's speed
        self.assertTrue(wait_until(lambda: any(abs(w or 0.0) > 0.5 for w in self.last_wheel_commands(probe)), 10),
                        'the wheels are not driven: %s' % self.last_wheel_commands(probe))

        rosnode.kill_nodes(['/air2/air2_sim'])   # roslaunch respawns it, its clock from 0
        # judged on the server's evidence: at 4x this node may reconnect to the new /clock only after it
        # has passed the time it was at, so its own clock need not go back
        status, text, ok = probe.wait_terminal(first, 30)
        with probe.lock:   # the old world's records share ROS times with the new world's
            del probe.joints[:], probe.truth[:]
        self.assertEqual(status, GoalStatus.ABORTED, '%s: %s' % (STATE_NAMES.get(status), text))
        self.assertFalse(ok)
        self.assertIn('ROS time jumped back to', text)   # not a reading's 'since ROS time jumped back'
        self.assertTrue(wait_until(lambda: self.last_wheel_commands(probe) == [0.0] * 4, 5),
                        self.last_wheel_commands(probe))

        fresh = actionlib.SimpleActionClient('air2_control', MotionControlAction)
        self.assertTrue(wait_until(lambda: fresh.wait_for_server(rospy.Duration(0.1)), 20),
                        'a client started after the jump never sees the server')
        # the new world's readings (a goal before them aborts: "no ... since ROS time jumped back")
        self.assertTrue(wait_until(lambda: probe.latest('joints') and probe.latest('truth'),
                                   20), 'no readings from the restarted simulator')
        self.assertTrue(probe.hold(0.5))
        second = probe.send(SPEED, 0.0, 0.0)
        self.assertTrue(probe.wait_active(second), "%s: %s" % (STATE_NAMES.get(probe.status(second)),
                                                               second.get_goal_status_text()))
        self.assertTrue(probe.wait_phase(second, 'driving', 20), 'the goal after the jump never drives')
        self.assertTrue(probe.hold(3.0))
        end = rospy.get_rostime().to_sec()
        self.assertEqual(probe.status(second), GoalStatus.ACTIVE, STATE_NAMES.get(probe.status(second)))
        mean = probe.mean_truth(end - 1.5, end)
        self.assertIsNotNone(mean)
        self.assertAlmostEqual(mean[0], SPEED, delta=0.25 * SPEED, msg='x_dot after the restart %r' % (mean,))
        probe.cancel_all()


if __name__ == '__main__':
    rospy.init_node('air2_control_time_jump_test')
    rostest.rosrun('tutorial_controller', 'air2_control_time_jump', Air2TimeJump)
