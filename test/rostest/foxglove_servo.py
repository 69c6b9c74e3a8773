#!/usr/bin/env python3
"""The Foxglove bridge on ROS 1 (``tutorial.launch foxglove:=true``, on the simulator's /clock as the launch
file runs by default; node ``ros1.foxglove_bridge``) judged by a Foxglove WebSocket client spoken from
Python (``lab.foxglove_client``): every channel with its ros1msg schema before any goal (the bridge
advertises them from their known types), the messages stamped with ROS time, a /control/error message decoded as the server sent it, a set-point outside the server's limits
refused (an error status, no goal), one within them taken (the servo goes there), a topic no client may
publish on, the gains as parameters judged by their specs and set through dynamic_reconfigure."""
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import Vector3

from rostest_support import sends_to, wait_until
from tutorial_controller.lab.foxglove_client import FoxgloveClient


class FoxgloveServo(unittest.TestCase):
    def test_a_foxglove_client_sees_the_servo_and_publishes_within_its_limits(self):
        lock, errors = threading.Lock(), []

        def on_error(msg):
            with lock:
                errors.append((msg.x, msg.y, msg.z))
        rospy.Subscriber('/control/error', Vector3, on_error, queue_size=100)
        self.assertTrue(wait_until(lambda: rospy.has_param('/foxglove_bridge/url'), 60, 0.1))
        client = FoxgloveClient(rospy.get_param('/foxglove_bridge/url'), timeout=60)
        try:
            # no goal yet: /control/error and the feedback have not been published, their channels are there
            expected = {'/control/error': 'geometry_msgs/Vector3', '/sensor/encoder/servo': 'sensor_msgs/JointState',
                        '/pid_control/status': 'actionlib_msgs/GoalStatusArray',
                        '/pid_control/feedback': 'tutorial_controller/TutorialActionFeedback'}
            client.wait_for(lambda: {c['topic'] for c in client.channels.values()} >= set(expected), what='channels')
            seen = {c['topic']: c for c in client.channels.values()}
            print('channels: %s' % sorted((t, c['schemaName'], c['schemaEncoding'], c['encoding']) for t, c in seen.items()))
            self.assertEqual({t: seen[t]['schemaName'] for t in expected}, expected)
            with lock:
                self.assertEqual(errors, [], 'a goal ran before the client published one')
            command = client.advertise('/cmd_pos', 'std_msgs/Float64')
            client.publish(command, {'data': 7.0})
            client.wait_for(lambda: any('outside ~position_limits' in s for s in client.statuses), what='the refusal')
            # the bridge's /cmd_pos reaches the client node only once it connected (rospy drops it otherwise)
            self.assertTrue(wait_until(lambda: sends_to('/foxglove_bridge', '/cmd_pos', '/TutorialClient'), 60, 0.05))
            client.publish(command, {'data': 0.6})   # /control/error comes with the goal
            self.assertEqual((seen['/control/error']['schemaEncoding'], seen['/control/error']['encoding']),
                             ('ros1msg', 'ros1'))
            self.assertIn('float64 x', seen['/control/error']['schema'])

            subscription = client.subscribe('/control/error')

            def decoded():
                return [Vector3().deserialize(payload) for _, payload in client.messages(subscription)]
            client.wait_for(lambda: any(m.x == 0.6 and abs(m.y - 0.6) < 0.05 for m in decoded()), timeout=120,
                            what='the servo near 0.6')
            with lock:
                server = set(errors)
            self.assertFalse(any(x == 7.0 for x, _, _ in server), 'the refused set-point reached the server')
            # the server's messages, as it sent them (those the test's subscriber heard)
            both = [m for m in decoded() if (m.x, m.y, m.z) in server]
            self.assertGreater(len(both), 0.5 * len(decoded()))
            # stamped with ROS time: the simulator's clock, which started at 0 (wall time is ~1.8e18 ns)
            stamps = [stamp for stamp, _ in client.messages(subscription)]
            now = rospy.get_rostime().to_nsec()
            self.assertTrue(0 < min(stamps) <= max(stamps) <= now, (min(stamps), max(stamps), now))
            self.assertTrue(rospy.get_param('/use_sim_time'))

            client.advertise('/motor/servo', 'std_msgs/Float64')
            client.wait_for(lambda: any('may publish only on /cmd_pos' in s for s in client.statuses), what='refusal')
            client.get_parameters(['kp', 'ki', 'kd'])
            client.wait_for(lambda: client.parameters.get('kp') == 1.5, what='the gains')
            client.set_parameters({'kp': 150.0}, 'bad')
            client.wait_for(lambda: any('~kp = 150.0' in s for s in client.statuses), what='the gain refusal')
            client.set_parameters({'kp': 2.0}, 'good')
            client.wait_for(lambda: client.parameters.get('kp') == 2.0, what='kp 2.0')
            print('statuses: %s' % client.statuses)
        finally:
            client.close()


if __name__ == '__main__':
    rospy.init_node('foxglove_servo_test')
    rostest.rosrun('tutorial_controller', 'foxglove_servo', FoxgloveServo)
