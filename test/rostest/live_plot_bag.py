#!/usr/bin/env python3
"""`live_plot --bag` plots a recorded run as `live_plot --png` plots it live: on one run of the PID, live_plot
records the three /control/error fields over 3 s of ROS time while the launch file's rosbag record records
the run; once the recorder is stopped (its bag closed), live_plot reads the bag over the same span of ROS
time and finds the same samples, give or take the one or two at each end of the span that the two
subscribers, each timing a message by its own arrival, put on either side of it."""
import os
import re
import subprocess
import unittest

import rosnode
import rospy
import rostest
from std_msgs.msg import Float64

from rostest_support import sends_to
from servo_test_support import ServoProbe, wait_until

FIELDS = ['/control/error/x', '/control/error/y', '/control/error/z']
DURATION = 3.0   # s of ROS time: 300 control steps at 100 Hz


def live_plot(*args):
    result = subprocess.run(['rosrun', 'tutorial_controller', 'live_plot'] + list(args) + FIELDS,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=60)
    print(result.stdout, result.stderr)
    counts = {label: int(n) for label, n in re.findall(r'(/control/error/[xyz]) (\d+)', result.stdout)}
    span = re.search(r'over ROS time ([\d.]+) to ([\d.]+) s', result.stdout)
    return result, counts, tuple(float(t) for t in span.groups()) if span else None


class LivePlotBag(unittest.TestCase):
    def test_the_bag_gives_the_live_plot(self):
        bag = rospy.get_param('~bag')
        probe = ServoProbe()
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        # rospy counts a connection before it sends on it: wait until /cmd_pos really reaches the client
        self.assertTrue(wait_until(lambda: sends_to(rospy.get_name(), '/cmd_pos', '/TutorialClient'), 30))
        probe.cmd_pos.publish(Float64(1.0))
        self.assertTrue(wait_until(lambda: probe.last_error() is not None, 10), 'no /control/error')
        live_png, bag_png = bag + '.live.png', bag + '.png'
        try:
            result, live, (start, end) = live_plot('--png', live_png, '--duration', str(DURATION))
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertEqual(sorted(live), FIELDS)
            self.assertGreater(min(live.values()), 30, live)
            # the recorder ends on its node's shutdown and closes the bag (bag.active renamed to bag)
            rosnode.kill_nodes(['/record_tutorial'])
            self.assertTrue(wait_until(lambda: os.path.isfile(bag) and not os.path.exists(bag + '.active'), 30),
                            'the bag was not closed')
            result, from_bag, span = live_plot('--bag', bag, '--png', bag_png, '--start', '%.6f' % start,
                                               '--duration', str(DURATION))
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertAlmostEqual(span[0], start, places=3)
            self.assertAlmostEqual(span[1], end, places=3)
            for field in FIELDS:
                self.assertLessEqual(abs(from_bag[field] - live[field]), 3, (field, live, from_bag))
            self.assertGreater(os.path.getsize(bag_png), 10000)
            # and a field the bag does not have is refused as live_plot refuses an unknown topic
            result, _, _ = live_plot('--bag', bag, '--png', bag_png, '/no/such/topic/x')
            self.assertEqual(result.returncode, 2)
            self.assertIn('no published topic is a prefix of it', result.stderr)
        finally:
            for path in (live_png, bag_png, bag):
                if os.path.exists(path):
                    os.remove(path)


if __name__ == '__main__':
    rospy.init_node('live_plot_bag_test')
    rostest.rosrun('tutorial_controller', 'live_plot_bag', LivePlotBag)
