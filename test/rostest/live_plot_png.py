#!/usr/bin/env python3
"""`rosrun tutorial_controller live_plot --png` records the chapter's three /control/error fields while the
PID runs a goal, writes the PNG and exits 0; a field that names no topic is refused with a clear error."""
import os
import re
import subprocess
import tempfile
import unittest

import rospy
import rostest
from std_msgs.msg import Float64

from servo_test_support import ServoProbe, wait_until

FIELDS = ['/control/error/x', '/control/error/y', '/control/error/z']
DURATION = 3.0   # s of ROS time: 300 control steps at 100 Hz


class LivePlotPng(unittest.TestCase):
    def test_records_and_writes_the_plot(self):
        probe = ServoProbe()
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        self.assertTrue(wait_until(lambda: probe.cmd_pos.get_num_connections() > 0, 30))
        probe.cmd_pos.publish(Float64(1.0))
        self.assertTrue(wait_until(lambda: probe.last_error() is not None, 10), 'no /control/error')
        with tempfile.TemporaryDirectory() as folder:
            png = os.path.join(folder, 'error.png')
            result = subprocess.run(['rosrun', 'tutorial_controller', 'live_plot', '--png', png,
                                     '--duration', str(DURATION)] + FIELDS,
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=40)
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertTrue(os.path.getsize(png) > 10000, png)
        counts = {label: int(n) for label, n in re.findall(r'(/control/error/[xyz]) (\d+)', result.stdout)}
        self.assertEqual(sorted(counts), FIELDS, result.stdout)
        start, end = (float(t) for t in re.search(r'over ROS time ([\d.]+) to ([\d.]+) s', result.stdout).groups())
        self.assertAlmostEqual(end - start, DURATION, places=3)
        # judged against the steps the server stamped in that span (each publishes one /control/error),
        # not against 100 Hz: under load the server skips the steps it is a period late for, many
        # of them. live_plot times a sample on arrival, a little after the server's stamp, so its span
        # is shifted against the server's by the delivery lag; 0.75 leaves 0.75 s of the 3 s for that.
        served = len([s for s in probe.steps if start <= s[1] <= end])
        print('live_plot recorded %r; the server stamped %d steps in its span' % (counts, served))
        self.assertGreaterEqual(served, 30, 'the server ran %d steps in %.3f-%.3f s' % (served, start, end))
        for label, n in counts.items():
            self.assertGreaterEqual(n, 0.75 * served, '%s; the server stamped %d steps in that span'
                                    % (result.stdout, served))

    def test_an_unknown_topic_is_refused(self):
        result = subprocess.run(['rosrun', 'tutorial_controller', 'live_plot', '--png', '/dev/null',
                                 '/no/such/topic/x'], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True, timeout=40)
        self.assertEqual(result.returncode, 2)
        self.assertIn('no published topic is a prefix of it', result.stderr)


if __name__ == '__main__':
    rospy.init_node('live_plot_png_test')
    rostest.rosrun('tutorial_controller', 'live_plot_png', LivePlotPng)
