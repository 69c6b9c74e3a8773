#!/usr/bin/env python3
"""A new goal takes over within one control period: from the /cmd_pos publish (through TutorialClient)
to the first /control/error carrying the new setpoint, in ROS time (1 ms clock), over SWITCHES switches
at 100 Hz in real time: the median within one period and the 90th percentile within two (a loaded
machine stalls a process for tens of ms now and then, so the worst case is printed, not asserted; the
stock execute-callback pattern needs about ten periods every time). Each replaced goal ends
PREEMPTED. The wall-clock figures are printed; the bench measures them properly."""
import time
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from std_msgs.msg import Float64

from servo_test_support import ServoProbe, wait_until
from tutorial_controller.msg import TutorialActionResult

SWITCHES = 20
PERIOD = 0.01


class GoalSwitch(unittest.TestCase):
    def test_switch_within_one_period(self):
        probe = ServoProbe()
        results = []
        rospy.Subscriber('/pid_control/result', TutorialActionResult,
                         lambda m: results.append((m.status.status, m.status.text)))
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        self.assertTrue(wait_until(lambda: probe.cmd_pos.get_num_connections() > 0, 30))
        ros_latency, wall_latency = [], []
        for n in range(SWITCHES):
            setpoint = (0.3 + 0.01 * n) * (1 if n % 2 else -1)
            sent_ros, sent_wall = rospy.get_rostime().to_sec(), time.monotonic()
            probe.cmd_pos.publish(Float64(setpoint))
            self.assertTrue(wait_until(lambda: any(e[2] == setpoint for e in probe.samples_since(sent_wall)), 5),
                            'setpoint %.2f never reached /control/error' % setpoint)
            first = next(e for e in probe.samples_since(sent_wall) if e[2] == setpoint)
            ros_latency.append(first[0] - sent_ros)
            wall_latency.append(first[1] - sent_wall)
            time.sleep(0.1)
        self.assertTrue(wait_until(lambda: len(results) >= SWITCHES - 1, 5), results)
        preempted = [r for r in results if r[0] == GoalStatus.PREEMPTED and 'preempted by a new goal' in r[1]]
        wall_sorted = sorted(wall_latency)
        print('goal switch latency over %d switches: ROS time max %.4f s; wall median %.2f ms, max %.2f ms'
              % (SWITCHES, max(ros_latency), 1000 * wall_sorted[len(wall_sorted) // 2], 1000 * wall_sorted[-1]))
        self.assertEqual(len(preempted), SWITCHES - 1, results)
        ros_sorted = sorted(ros_latency)
        self.assertLessEqual(ros_sorted[len(ros_sorted) // 2], PERIOD + 1e-6, ros_latency)
        self.assertLessEqual(ros_sorted[int(0.9 * len(ros_sorted)) - 1], 2 * PERIOD + 1e-6, ros_latency)


if __name__ == '__main__':
    rospy.init_node('pid_goal_switch_test')
    rostest.rosrun('tutorial_controller', 'pid_goal_switch', GoalSwitch)
