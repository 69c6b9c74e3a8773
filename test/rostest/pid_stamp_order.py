#!/usr/bin/env python3
"""A false time jump is impossible: three clients whose clocks run 50 ms ahead, 50 ms behind and
level with the server's send 20 goals/s each for 5 s. No goal ends "ROS time jumped back" (only the
server's own clock going back is a restart); every goal ends in a terminal state; the goals stamped before
the goal the server holds are canceled on arrival, as actionlib defines (their count is printed); the
server still runs a goal afterwards."""
import time
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from flood_support import FloodRecorder
from servo_test_support import ServoProbe, wait_until

CLIENTS = ['ahead', 'behind', 'level']


class StampOrder(unittest.TestCase):
    def test_no_false_jump(self):
        probe = ServoProbe()
        recorder = FloodRecorder()
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        sent, span = recorder.run_flood(CLIENTS, 40)
        self.assertTrue(all(sent.values()), sent)
        time.sleep(0.5)
        recorder.send('last', 0.4, offset=1.0)   # ahead of them all: it takes over and ends the last one
        self.assertTrue(wait_until(lambda: recorder.first_feedback('last') is not None, 10))
        self.assertTrue(wait_until(lambda: not recorder.unfinished(CLIENTS, sent), 30),
                        recorder.unfinished(CLIENTS, sent)[:5])
        with recorder.lock:
            results = dict(recorder.results)
        jumps = [(g, r) for g, r in results.items() if 'jumped back' in r[1]]
        canceled = [g for g, r in results.items() if 'another goal was received' in r[1]]
        aborted = [(g, r) for g, r in results.items() if r[0] == GoalStatus.ABORTED]
        print('stamp order: %r sent; %d results; %d canceled on arrival as older than the held goal (by '
              'client: %r); %d aborted' % (sent, len(results), len(canceled),
                                         {c: sum(g.startswith(c) for g in canceled) for c in CLIENTS}, len(aborted)))
        self.assertEqual(jumps, [])
        self.assertEqual(aborted, [])
        self.assertTrue(canceled, 'clients with clocks 100 ms apart: some goals must arrive older than the held one')
        self.assertNotIn('last', results)   # still running
        probe.cancel_all()


if __name__ == '__main__':
    rospy.init_node('pid_stamp_order_test')
    rostest.rosrun('tutorial_controller', 'pid_stamp_order', StampOrder)
