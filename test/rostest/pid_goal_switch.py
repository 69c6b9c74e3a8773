#!/usr/bin/env python3
"""A new goal takes over within one control period, by the server's own stamps: over SWITCHES switches
through TutorialClient (/cmd_pos) at 100 Hz in real time, the replaced goal ends PREEMPTED and the new
goal's first control step (its feedback stamp) comes, in the median, within one period of that end (its
result stamp): the first command goes out in the goal callback, not at a later tick (the stock
execute-callback pattern needs about ten periods). The end-to-end latency from the /cmd_pos publish, which includes this test's
and the client's scheduling on a loaded machine, is printed, not asserted; the bench measures it."""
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
        wall_sorted, ros_sorted = sorted(wall_latency), sorted(ros_latency)
        print('goal switch latency from /cmd_pos over %d switches: ROS time median %.4f s, max %.4f s; wall '
              'median %.2f ms, max %.2f ms' % (SWITCHES, ros_sorted[len(ros_sorted) // 2], ros_sorted[-1],
                                              1000 * wall_sorted[len(wall_sorted) // 2], 1000 * wall_sorted[-1]))
        self.assertEqual(len(preempted), SWITCHES - 1, results)
        with probe.lock:
            first_step = {}
            for goal, stamp, _ in probe.steps:
                first_step.setdefault(goal, stamp)
            ends = dict(probe.results)
        goals = sorted(first_step, key=first_step.get)
        self.assertEqual(len(goals), SWITCHES, goals)
        takeover = []
        for replaced, new in zip(goals, goals[1:]):
            status, text, ended = ends[replaced]
            self.assertEqual(status, GoalStatus.PREEMPTED, text)
            takeover.append(first_step[new] - ended)
        ordered = sorted(takeover)
        print('server: new goal\'s first step after the replaced goal\'s end: median %.4f s, max %.4f s'
              % (ordered[len(ordered) // 2], ordered[-1]))
        # the median: a loaded machine can stall the server inside one goal callback for tens of ms,
        # which is the OS, not a later tick; the stock pattern's ~0.1 s
        # would put every switch, so the median, far beyond one period
        self.assertGreaterEqual(ordered[0], -1e-6, takeover)
        self.assertLessEqual(ordered[len(ordered) // 2], PERIOD + 1e-6, takeover)


if __name__ == '__main__':
    rospy.init_node('pid_goal_switch_test')
    rostest.rosrun('tutorial_controller', 'pid_goal_switch', GoalSwitch)
