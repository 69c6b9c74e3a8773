#!/usr/bin/env python3
"""Falling behind the clock is not silence: at 10x real time, with the default ~sensor_timeout
(0.5 s of ROS time, 50 ms of wall time), goals through /cmd_pos every simulated second for 200 simulated
seconds: none is ABORTED (a server that counted the steps it did not run as silence would abort some
"encoder silent" while the encoder is fine). The simulator's achieved real-time factor is printed."""
import time
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from std_msgs.msg import Float64

from servo_test_support import ServoProbe, wait_until
from tutorial_controller.msg import TutorialActionResult

GOALS = 200


class HighRtf(unittest.TestCase):
    def test_no_false_aborts(self):
        probe = ServoProbe()
        results = []
        rospy.Subscriber('/pid_control/result', TutorialActionResult,
                         lambda m: results.append((m.status.status, m.status.text)), queue_size=1000)
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        self.assertTrue(wait_until(lambda: probe.cmd_pos.get_num_connections() > 0, 30))
        start_sim, wall0 = rospy.get_rostime().to_sec(), time.monotonic()
        for n in range(GOALS):
            probe.cmd_pos.publish(Float64(0.5 if n % 2 else -0.5))
            due = start_sim + (n + 1) * 1.0
            self.assertTrue(wait_until(lambda: rospy.get_rostime().to_sec() >= due, 30))
        rtf = (rospy.get_rostime().to_sec() - start_sim) / (time.monotonic() - wall0)
        self.assertTrue(wait_until(lambda: len(results) >= GOALS - 1, 20), len(results))
        aborted = [r for r in results if r[0] == GoalStatus.ABORTED]
        print('rtf 10: %d goals, %d results, %d aborted, achieved real-time factor %.2f' % (
            GOALS, len(results), len(aborted), rtf))
        self.assertEqual(aborted, [])
        # on a loaded shared machine the simulator falls short of 10x: above 2.5 still far beyond the
        # 1x at which a 0.5 s timeout is 0.5 wall s; below it the scenario was not tested
        self.assertGreater(rtf, 2.5, 'the simulator did not run fast: the scenario was not tested')


if __name__ == '__main__':
    rospy.init_node('pid_high_rtf_test')
    rostest.rosrun('tutorial_controller', 'pid_high_rtf', HighRtf)
