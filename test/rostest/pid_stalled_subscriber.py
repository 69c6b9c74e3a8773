#!/usr/bin/env python3
"""A subscriber that stops reading (a suspended ``rostopic echo``) cannot stall the controller.

The server publishes /control/error and the action feedback synchronously, under its action lock, every
control step. Two raw TCPROS subscribers connect to them and never read; their sockets fill after a few
seconds. The controller must go on: goals keep settling until the server has dropped both stalled
connections (its stall guard: a bounded send buffer and a send timeout), and /control/error shows no long
gap. Without the guard the control thread blocks on the first full socket for good: no goal settles after
that (once Linux has grown the send buffer to its 4 MB, some minutes of goals into the run)."""
import time
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Vector3

from rostest_support import StalledSubscriber
from servo_test_support import ServoProbe, wait_until
from tutorial_controller.msg import TutorialActionFeedback

SETPOINTS = (1.0, -0.5)
TOLERANCE = 0.03       # rad
MAX_GAP = 2.0          # s of ROS time between two control steps (a 50 ms send timeout is 0.25 s at 5x)
PATIENCE = 60.0        # wall s for the sockets to fill and the server to drop them


class StalledSubscribers(unittest.TestCase):
    def test_control_goes_on(self):
        probe = ServoProbe()
        self.assertTrue(probe.wait_for_server() and probe.wait_for_encoder())
        stalled = [StalledSubscriber('/TutorialServer', '/control/error', Vector3),
                   StalledSubscriber('/TutorialServer', '/pid_control/feedback', TutorialActionFeedback)]
        # the publisher answers the handshake before it adds the connection to its list
        self.assertTrue(wait_until(lambda: all(s.connected() for s in stalled), 10.0),
                        'the server does not list the connections')
        start, deadline, goals = rospy.get_rostime().to_sec(), time.monotonic() + PATIENCE, 0
        while any(s.connected() for s in stalled) and time.monotonic() < deadline:
            setpoint = SETPOINTS[goals % len(SETPOINTS)]
            handle = probe.send(setpoint)
            goals += 1
            self.assertTrue(probe.wait_settled_near(setpoint, TOLERANCE, 30),
                            'goal %d never settled at %.2f: last %r' % (goals, setpoint, probe.last_error()))
            self.assertEqual(probe.status(handle), GoalStatus.ACTIVE, handle.get_goal_status_text())
        dropped_at = rospy.get_rostime().to_sec()
        for subscriber in stalled:
            self.assertFalse(subscriber.connected(), 'the stalled %s connection was kept' % subscriber.topic)
            subscriber.close()
        # and after the drops the loop runs on
        handle = probe.send(0.3)
        self.assertTrue(probe.wait_settled_near(0.3, TOLERANCE, 30), 'no goal settles after the drops')
        # the gaps between the server's own step stamps (its per-step feedback to this healthy probe), not
        # between this test's arrivals, which lag and bunch up under load
        with probe.lock:
            times = sorted(s[1] for s in probe.steps if s[1] >= start)
        gaps = [b - a for a, b in zip(times, times[1:])]
        print('stalled subscribers dropped within %.1f s of ROS time (%d goals settled meanwhile); '
              'longest gap between control steps %.3f s' % (dropped_at - start, goals, max(gaps)))
        self.assertLessEqual(max(gaps), MAX_GAP)
        probe.cancel_all()


if __name__ == '__main__':
    rospy.init_node('pid_stalled_subscriber_test')
    rostest.rosrun('tutorial_controller', 'pid_stalled_subscriber', StalledSubscribers)
