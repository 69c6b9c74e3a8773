#!/usr/bin/env python3
"""servo_sim never blocks on a subscriber: raw TCPROS subscribers of /clock and of the encoder that never
read (a suspended ``rostopic echo``, a node across a cut link) fill their sockets; the simulator drops them
and goes on at its pace, for its other subscribers too.

Judged on what this test's own (rospy) subscriber receives: the encoder's stamps, one every 10 ms of
simulated time with none missing, and the simulated time they advance per wall second while the stalled
sockets fill and after the drops, against the same measured in the seconds before (side by side, so that
the machine's load cancels out). Without the guard the simulator blocks in its socket write once a stalled socket is full:
its clock and encoder stop for everyone."""
import threading
import time
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from rostest_support import StalledSubscriber
from servo_sim_support import SimProbe, wait_until

RTF = 5.0
ENCODER_PERIOD = 0.01
PATIENCE = 90.0         # wall s for the stalled sockets to fill and be dropped
BEFORE = AFTER = 5.0    # wall s watched before the stall and after the drops
MIN_PACE_RATIO = 0.5    # of the pace before: a blocked simulator has none; the load of a shared machine moves it by 20 %
MAX_WALL_GAP = 1.0      # s between two encoder readings arriving (a blocked simulator: for ever)


class WallRecorder(object):
    """(wall s of arrival, stamp s) of each encoder reading."""

    def __init__(self):
        self.lock = threading.Lock()
        self.readings = []
        rospy.Subscriber('/sensor/encoder/servo', JointState, self._on, queue_size=1000, tcp_nodelay=True)

    def _on(self, msg):
        with self.lock:
            self.readings.append((time.monotonic(), msg.header.stamp.to_sec()))

    def between(self, start, end):
        with self.lock:
            return [r for r in self.readings if start <= r[0] < end]


def pace(readings):
    """Simulated s per wall s over the readings."""
    return (readings[-1][1] - readings[0][1]) / (readings[-1][0] - readings[0][0])


class StalledSubscribers(unittest.TestCase):
    def test_the_simulator_keeps_its_pace(self):
        probe = SimProbe(clock=True)
        wall = WallRecorder()
        self.assertTrue(probe.wait_for_encoder())
        time.sleep(BEFORE)
        stall_start = time.monotonic()
        stalled = [StalledSubscriber('/servo_sim', '/clock', Clock),
                   StalledSubscriber('/servo_sim', '/sensor/encoder/servo', JointState)]
        self.assertTrue(wait_until(lambda: all(s.connected() for s in stalled), 10.0),
                        'the simulator does not list the connections')
        start_stamp = probe.last()[1]
        deadline = time.monotonic() + PATIENCE
        wait_until(lambda: not any(s.connected() for s in stalled) or time.monotonic() > deadline, PATIENCE + 5,
                   poll=0.5)
        dropped = [s.topic for s in stalled if not s.connected()]
        dropped_stamp = probe.last()[1]
        self.assertTrue(probe.wait_stamp(dropped_stamp + AFTER * RTF * 0.5, 30), 'the encoder stopped')
        time.sleep(AFTER)
        end = time.monotonic()
        before, during = wall.between(stall_start - BEFORE, stall_start), wall.between(stall_start, end)
        arrivals = [r[0] for r in during]
        wall_gap = max(b - a for a, b in zip(arrivals, arrivals[1:]))
        with probe.lock:
            readings = [(e[1], e[0]) for e in probe.encoder if e[1] >= start_stamp]
            clock = list(probe.clock)
        for s in stalled:
            s.close()
        stamps = [r[0] for r in readings]
        steps = [b - a for a, b in zip(stamps, stamps[1:])]
        print('stalled subscribers dropped: %s after %.1f s of simulated time; %d encoder readings over %.1f s '
              'simulated, largest step between stamps %.4f s; pace %.2f before, %.2f from the stall on (asked '
              '%g); longest wall gap between readings %.3f s; /clock messages received %d' % (
                  dropped, dropped_stamp - start_stamp, len(stamps), stamps[-1] - stamps[0], max(steps),
                  pace(before), pace(during), RTF, wall_gap, len(clock)))
        self.assertEqual(sorted(dropped), ['/clock', '/sensor/encoder/servo'], 'a stalled connection was kept')
        self.assertLess(max(steps), ENCODER_PERIOD + 1e-6, 'encoder readings missing: the loop stalled')
        self.assertGreaterEqual(pace(during), MIN_PACE_RATIO * pace(before))
        self.assertLess(wall_gap, MAX_WALL_GAP)
        with probe.lock:
            late_clock = [t for t in probe.clock if t >= dropped_stamp]
        self.assertTrue(late_clock, 'the rospy /clock subscriber hears nothing after the drops')


if __name__ == '__main__':
    rospy.init_node('servo_sim_stalled_subscriber_test')
    rostest.rosrun('tutorial_controller', 'servo_sim_stalled_subscriber', StalledSubscribers)
