#!/usr/bin/env python3
"""A goal that reaches the server after a simulator restart (ROS time jumped back) but before the new
simulator's first reading does not start from the old world's position.

The old world leaves the servo at 1.0; the new one starts it at 0. The relay holds the new world's readings
back, and the goal is sent once the new world's ROS time has passed the old world's last reading: that
reading is then younger than ``~sensor_timeout`` (10 s here) by the clock, so only the server's having
dropped it at the jump keeps the goal from starting on it. The goal must end with a reason before any step,
or run only on the new world's readings once the relay passes them. The judge is the server's evidence:
its step stamps and positions (the action feedback), its result text and stamp.
"""
import unittest

import rosnode
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from servo_test_support import STATE_NAMES, TERMINAL, EncoderRelay, ServoProbe, goal_id, wait_until

OLD_POSITION = 1.0
SENSOR_TIMEOUT = 10.0   # the launch file's ~sensor_timeout
MARGIN = 0.5            # s of ROS time past the old world's last reading before the goal is sent
ATTEMPTS = 3


class RestartBeforeReading(unittest.TestCase):
    def steps_of(self, probe, handle):
        key = goal_id(handle)
        with probe.lock:
            return [s for s in probe.steps if s[0] == key]

    def first_event_at(self, probe, handle):
        """The server's ROS time (s) of its first step or its result for the goal, or None."""
        steps = self.steps_of(probe, handle)
        with probe.lock:
            result = probe.results.get(goal_id(handle))
        times = [s[1] for s in steps[:1]] + ([result[2]] if result else [])
        return min(times) if times else None

    def test_goal_between_the_jump_and_the_first_reading(self):
        probe, relay = ServoProbe(), EncoderRelay()
        self.assertTrue(probe.wait_for_server())
        self.assertTrue(relay.pass_readings())
        old = probe.send(OLD_POSITION)
        self.assertTrue(probe.wait_active(old))
        self.assertTrue(probe.wait_settled_near(OLD_POSITION, 0.05, 30), 'the old world\'s goal never got there')
        probe.cancel_all()
        self.assertIn(probe.wait_terminal(old)[0], TERMINAL)
        relay.mode = 'off'
        before = rospy.get_rostime().to_sec()
        old_position = self.steps_of(probe, old)[-1][2]

        rosnode.kill_nodes(['/servo_sim'])   # roslaunch respawns it: its clock from 0, the servo at 0
        self.assertTrue(wait_until(lambda: 0 < rospy.get_rostime().to_sec() < before, 30), 'time never jumped back')
        old_last = relay.sent[-1][0]   # ROS s: the old world's last reading passed on (none since: relay off)
        self.assertTrue(wait_until(lambda: rospy.get_rostime().to_sec() >= old_last + MARGIN, 30),
                        'the new world\'s time never passed the old world\'s last reading')

        # the server's clock may lag this process's: a goal it took before its time passed old_last
        # proves nothing (the old reading then looks as if from the future), so another is sent
        for attempt in range(ATTEMPTS):
            handle = probe.send(-0.5)
            self.assertTrue(wait_until(lambda: self.first_event_at(probe, handle) is not None, 10),
                            'the server neither stepped nor ended the goal sent before the new world\'s first reading')
            taken_at = self.first_event_at(probe, handle)
            if old_last < taken_at:
                break
            print('attempt %d: the server took the goal at %.3f s, before the old world\'s last reading (%.3f s)'
                  % (attempt + 1, taken_at, old_last))
            probe.cancel_all()
            probe.wait_terminal(handle)
        self.assertLess(old_last, taken_at, 'the server\'s clock never passed the old world\'s last reading')
        self.assertLess(taken_at, old_last + SENSOR_TIMEOUT, 'the goal came too late to tell anything')
        self.assertEqual(relay.sent[-1][0], old_last, 'a reading of the new world was passed on')

        # the new world's readings come; a goal still running must step on them alone
        self.assertTrue(relay.pass_readings())
        status = probe.status(handle)
        steps = self.steps_of(probe, handle)
        with probe.lock:
            result = probe.results.get(goal_id(handle))
        print('goal taken at %.3f s (old world\'s last reading at %.3f s, at %.4f rad): %s %r; first steps %r' % (
            taken_at, old_last, old_position, STATE_NAMES.get(status), result and result[1], steps[:3]))
        on_old = [s for s in steps if abs(s[2] - old_position) < 0.5]
        self.assertEqual(on_old[:3], [], 'the goal stepped on the old world\'s position %.4f' % old_position)
        if status in TERMINAL:
            self.assertTrue(result and result[1], 'the goal ended without a reason')
        else:
            self.assertEqual(status, GoalStatus.ACTIVE, STATE_NAMES.get(status))
            self.assertTrue(wait_until(lambda: self.steps_of(probe, handle), 10), 'no step on the new readings')
        probe.cancel_all()


if __name__ == '__main__':
    rospy.init_node('pid_restart_before_reading_test')
    rostest.rosrun('tutorial_controller', 'pid_restart_before_reading', RestartBeforeReading)
