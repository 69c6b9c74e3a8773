#!/usr/bin/env python3
"""A simulator never blocks on a subscriber: raw TCPROS subscribers of its topics (``~stalled``: topic and
type, /clock among them where it fills in the test's time) that never read (a suspended ``rostopic echo``,
a node across a cut link) fill their sockets; the simulator (``~sim_node``) drops them and goes on at its
pace, for its other subscribers too (``~reading_topic``, a JointState every ``~reading_period`` s).

Judged on what this test's own (rospy) subscribers receive: the readings' stamps, one every period of
simulated time with none missing, and the simulated time they advance per wall second from the stall on
against the same in the seconds before (side by side, so that the machine's load cancels out). Without the
guard the simulator blocks in its socket write once a stalled socket is full: its clock and readings stop
for everyone."""
import threading
import time
import unittest

import roslib.message
import rospy
import rostest
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from rostest_support import StalledSubscriber, wait_until

PATIENCE = 120.0        # wall s for the stalled sockets to fill and be dropped
BEFORE = AFTER = 5.0    # wall s watched before the stall and after the drops
MIN_PACE_RATIO = 0.5    # of the pace before: a blocked simulator has none; load alone moves it far less
MAX_WALL_GAP = 1.0      # s between two readings arriving (a blocked simulator: for ever)


class Recorder(object):
    """(wall s of arrival, stamp s) of each reading, and the /clock values heard."""

    def __init__(self, topic):
        self.lock = threading.Lock()
        self.readings, self.clock = [], []
        rospy.Subscriber(topic, JointState, self._on_reading, queue_size=1000, tcp_nodelay=True)
        rospy.Subscriber('/clock', Clock, self._on_clock, queue_size=1000, tcp_nodelay=True)

    def _on_reading(self, msg):
        with self.lock:
            self.readings.append((time.monotonic(), msg.header.stamp.to_sec()))

    def _on_clock(self, msg):
        with self.lock:
            self.clock.append(msg.clock.to_sec())

    def between(self, start, end):
        with self.lock:
            return [r for r in self.readings if start <= r[0] < end]

    def last_stamp(self):
        with self.lock:
            return self.readings[-1][1] if self.readings else None


def pace(readings):
    """Simulated s per wall s over the readings."""
    return (readings[-1][1] - readings[0][1]) / (readings[-1][0] - readings[0][0])


class StalledSubscribers(unittest.TestCase):
    def test_the_simulator_keeps_its_pace(self):
        node, topic = rospy.get_param('~sim_node'), rospy.resolve_name(rospy.get_param('~reading_topic'))
        period = rospy.get_param('~reading_period')
        rec = Recorder(topic)
        self.assertTrue(wait_until(lambda: rec.last_stamp() is not None, 60), 'no readings on %s' % topic)
        time.sleep(BEFORE)
        stall_start = time.monotonic()
        stalled = [StalledSubscriber(node, rospy.resolve_name(name), roslib.message.get_message_class(kind))
                   for name, kind in rospy.get_param('~stalled')]
        self.assertTrue(wait_until(lambda: all(s.connected() for s in stalled), 10.0),
                        'the simulator does not list the connections')
        start_stamp = rec.last_stamp()
        deadline = time.monotonic() + PATIENCE
        wait_until(lambda: not any(s.connected() for s in stalled) or time.monotonic() > deadline, PATIENCE + 5,
                   poll=0.5)
        dropped = [s.topic for s in stalled if not s.connected()]
        dropped_stamp = rec.last_stamp()
        time.sleep(AFTER)
        end = time.monotonic()
        for s in stalled:
            s.close()
        before, during = rec.between(stall_start - BEFORE, stall_start), rec.between(stall_start, end)
        self.assertTrue(during and during[-1][1] > dropped_stamp, 'the readings stopped')
        stamps = [r[1] for r in during]
        steps = [b - a for a, b in zip(stamps, stamps[1:])]
        arrivals = [r[0] for r in during]
        wall_gap = max(b - a for a, b in zip(arrivals, arrivals[1:]))
        with rec.lock:
            late_clock = [t for t in rec.clock if t >= dropped_stamp]
        print('%s: stalled subscribers dropped: %s after %.1f s of simulated time; %d readings over %.1f s '
              'simulated, largest step between stamps %.4f s; pace %.2f before, %.2f from the stall on; longest '
              'wall gap between readings %.3f s' % (node, dropped, dropped_stamp - start_stamp, len(stamps),
                                                    stamps[-1] - stamps[0], max(steps), pace(before),
                                                    pace(during), wall_gap))
        self.assertEqual(sorted(dropped), sorted(s.topic for s in stalled), 'a stalled connection was kept')
        self.assertLess(max(steps), period + 1e-6, 'readings missing: the loop stalled')
        self.assertGreaterEqual(pace(during), MIN_PACE_RATIO * pace(before))
        self.assertLess(wall_gap, MAX_WALL_GAP)
        self.assertTrue(late_clock, 'the rospy /clock subscriber hears nothing after the drops')


if __name__ == '__main__':
    rospy.init_node('sim_stalled_subscriber_test')
    rostest.rosrun('tutorial_controller', 'sim_stalled_subscriber', StalledSubscribers)
