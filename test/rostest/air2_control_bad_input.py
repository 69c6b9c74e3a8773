#!/usr/bin/env python3
"""air2_control and its cmd_vel client on bad input: every bad goal ends ABORTED with a reason and the
server goes on serving; a silent IMU aborts the running goal and stops the wheels; the client sends a
goal per good Twist and none for a bad one."""
import threading
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Twist
from sensor_msgs.msg import Imu

from air2_control_support import STATE_NAMES, Air2ControlProbe, wait_until
from tutorial_controller.msg import MotionControlActionGoal

NAN, INF = float('nan'), float('inf')


class ImuRelay(object):
    """Passes imu to imu_relay (the server's IMU) until unplugged."""

    def __init__(self):
        self.plugged = threading.Event()
        self.plugged.set()
        self.pub = rospy.Publisher('imu_relay', Imu, queue_size=10)
        rospy.Subscriber('imu', Imu, self._on_imu, queue_size=10, tcp_nodelay=True)

    def _on_imu(self, msg):
        if self.plugged.is_set():
            self.pub.publish(msg)


class BadInput(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.relay = ImuRelay()
        cls.probe = Air2ControlProbe()
        cls.goals = []   # (stamp, goal) of every goal the server was sent, by anyone
        rospy.Subscriber('air2_control/goal', MotionControlActionGoal,
                         lambda m: cls.goals.append((m.goal_id.stamp, m.goal)), queue_size=100)
        assert cls.probe.wait_ready(), 'no server or no sensors'

    def expect_abort(self, goal, words):
        handle = self.probe.send(*goal)
        status, text, ok = self.probe.wait_terminal(handle)
        self.assertEqual(status, GoalStatus.ABORTED, '%r: %s (%s)' % (goal, STATE_NAMES.get(status), text))
        self.assertFalse(ok)
        self.assertIn(words, text)

    def test_1_bad_goals_are_aborted_with_a_reason_and_the_server_goes_on(self):
        for goal, words in [((NAN, 0.0, 0.0), 'not finite'), ((0.0, INF, 0.0), 'not finite'),
                            ((0.0, 0.0, -INF), 'not finite'), ((0.08, 0.08, 0.0), 'max_linear_speed'),
                            ((0.0, 0.0, 0.5), 'max_angular_speed')]:
            self.expect_abort(goal, words)
        # a bad goal arriving while a good one drives: the good one is preempted, the bad one aborted,
        # and the wheels are stopped
        good = self.probe.send(0.05, 0.0, 0.0)
        self.assertTrue(self.probe.wait_phase(good, 'driving', 30))
        self.assertTrue(self.probe.hold(1.0))
        self.expect_abort((NAN, 0.0, 0.0), 'not finite')
        self.assertEqual(self.probe.status(good), GoalStatus.PREEMPTED)
        aborted = rospy.get_rostime().to_sec()
        self.assertTrue(self.probe.hold(1.5))
        for _, steering, wheels in self.probe.between('joints', aborted + 1.0, aborted + 1.5):
            self.assertLess(max(abs(w) for w in wheels), 0.3, wheels)
        # and it still serves
        again = self.probe.send(0.0, 0.0, 0.1)
        self.assertTrue(self.probe.wait_phase(again, 'driving', 30), 'server stopped serving')
        self.assertEqual(self.probe.last_feedback(again).mode, 'orientation')
        again.cancel()
        self.assertEqual(self.probe.wait_terminal(again)[0], GoalStatus.PREEMPTED)

    def test_2_cmd_vel_client_forwards_good_twists_only(self):
        pub = rospy.Publisher('cmd_vel', Twist, queue_size=10)
        self.assertTrue(wait_until(lambda: pub.get_num_connections() > 0, 30), 'no client on cmd_vel')
        before = len(self.goals)
        bad = Twist()
        bad.linear.x = NAN
        pub.publish(bad)
        lifted = Twist()
        lifted.linear.z = 0.01
        pub.publish(lifted)
        good = Twist()
        good.linear.y, good.angular.z = 0.03, 0.05
        pub.publish(good)
        self.assertTrue(wait_until(lambda: len(self.goals) > before, 10), 'the client sent no goal')
        self.assertTrue(self.probe.hold(1.0))
        sent = [goal for _, goal in self.goals[before:]]
        self.assertEqual(len(sent), 1, sent)
        self.assertEqual((sent[0].x_dot, sent[0].y_dot, sent[0].theta_dot), (0.0, 0.03, 0.05))
        stop = Twist()
        pub.publish(stop)     # a zero Twist: stop mode
        self.assertTrue(wait_until(lambda: len(self.goals) > before + 1, 10))
        # actionlib drops a goal stamped before the current one: the next test's goal, stamped by this
        # process's clock, must come after the client's (clocks of two processes differ by a few ms)
        last_stamp = self.goals[-1][0]
        self.assertTrue(wait_until(lambda: rospy.get_rostime() > last_stamp, 10))

    def test_3_silent_imu_aborts_and_stops_the_wheels(self):
        handle = self.probe.send(0.0, 0.0, 0.1)
        self.assertTrue(self.probe.wait_phase(handle, 'driving', 30))
        self.assertTrue(self.probe.hold(1.0))
        self.relay.plugged.clear()
        unplugged = rospy.get_rostime().to_sec()
        status, text, ok = self.probe.wait_terminal(handle, 20)
        self.assertEqual(status, GoalStatus.ABORTED, '%s (%s)' % (STATE_NAMES.get(status), text))
        self.assertIn('imu_relay silent', text)
        aborted = rospy.get_rostime().to_sec()
        timeout = rospy.get_param('/air2/air2_server/sensor_timeout')
        self.assertLess(aborted - unplugged, timeout + 1.0)
        self.assertTrue(self.probe.hold(1.5))
        for _, steering, wheels in self.probe.between('joints', aborted + 1.0, aborted + 1.5):
            self.assertLess(max(abs(w) for w in wheels), 0.3, wheels)
        # a goal while the IMU is silent is refused with the reason, and the server recovers with it
        self.expect_abort((0.05, 0.0, 0.0), 'imu_relay silent')
        self.relay.plugged.set()
        self.assertTrue(self.probe.hold(0.5))
        recovered = self.probe.send(0.05, 0.0, 0.0)
        self.assertTrue(self.probe.wait_active(recovered))
        recovered.cancel()


if __name__ == '__main__':
    rospy.init_node('air2_control_bad_input_test')
    rostest.rosrun('tutorial_controller', 'air2_control_bad_input', BadInput)
