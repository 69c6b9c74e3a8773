#!/usr/bin/env python3
"""A reading in flight is not silence: ``ros.tuning.readers.ReaderBehind`` on a real rospy subscriber.

rospy reads a message off the socket, then deserializes it and runs the callbacks in the same reader
thread. While that thread holds a message it has read (it lost the CPU or the GIL; here: its callback
blocks), the kernel's socket is empty, so "bytes waiting" alone would call the sensor silent. At 10x real
time, on a loaded machine, that would make a live encoder look silent."""
import threading
import unittest

import rospy
import rostest
from std_msgs.msg import String

from rostest_support import wait_until
from tutorial_controller.ros.tuning import Tuning, publisher
from tutorial_controller.ros.tuning.clock import ClockBatching
from tutorial_controller.ros.tuning.readers import ReaderBehind, bytes_waiting

TOPIC = '/reader_behind'


class ReaderBehindTest(unittest.TestCase):
    def test_a_message_read_but_not_delivered_is_behind(self):
        release, delivered = threading.Event(), []
        release.set()

        def on_message(msg):
            release.wait()
            delivered.append(msg.data)
        sub = rospy.Subscriber(TOPIC, String, on_message, queue_size=1, tcp_nodelay=True)
        tuning = Tuning(True)
        behind = ReaderBehind(tuning, sub)
        received_by = ClockBatching(tuning, sub).bytes_received   # what rospy read on the connections
        pub = publisher(tuning, TOPIC, String)
        self.assertTrue(wait_until(lambda: pub.get_num_connections() == 1 and sub.get_num_connections() == 1, 20))
        # the connection counts before the subscriber has read the publisher's handshake off its socket
        self.assertTrue(wait_until(lambda: bytes_waiting(sub) == 0, 10), 'the handshake never read')
        self.assertFalse(behind.behind(), 'nothing sent yet')

        def first_delivered():              # a message sent before the connection is up is lost: resend
            pub.publish(String('first'))
            return wait_until(lambda: bool(delivered), 0.2)
        self.assertTrue(wait_until(first_delivered, 20))   # delivered: the connection has a mark now
        self.assertTrue(wait_until(lambda: bytes_waiting(sub) == 0, 10))
        rospy.sleep(0.2)
        del delivered[:]
        self.assertFalse(behind.behind(), 'delivered: nothing held')

        release.clear()                     # the reader thread takes the next one and blocks in the callback
        received = received_by()
        pub.publish(String('second'))
        self.assertTrue(wait_until(lambda: received_by() > received, 10))
        self.assertEqual(bytes_waiting(sub), 0, 'the socket is empty: rospy read the message')
        self.assertEqual(delivered, [])
        self.assertTrue(behind.behind(), 'read but not handed over: the reader is behind, not silent')

        release.set()
        self.assertTrue(wait_until(lambda: delivered == ['second'], 10))
        self.assertTrue(wait_until(lambda: not behind.behind(), 10), 'delivered: nothing held any more')

if __name__ == '__main__':
    rospy.init_node('rospy_reader_behind_test')
    rostest.rosrun('tutorial_controller', 'rospy_reader_behind', ReaderBehindTest)
