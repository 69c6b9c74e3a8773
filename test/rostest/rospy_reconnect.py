#!/usr/bin/env python3
"""Does a rospy (1.15.15) subscriber reconnect when its publisher drops the connection? No: it waits for
the master's next publisherUpdate, which comes only when the topic's publishers change. The stall guard's
Reconnector (ros1/tuning/publishers.py) sends that update itself, so a dropped subscriber comes back.

A real rospy subscriber is made to stall: its callback blocks (rospy runs callbacks in the connection's
receive thread, so nothing reads the socket), the guarded publisher's socket fills and the guard drops the
connection. Then the callback is released: the subscriber reads what was buffered, sees the connection
close, and either stays silent (no reconnector) or is connected again (reconnector)."""
import threading
import time
import unittest

import rospy
import rostest
from std_msgs.msg import String

from rostest_support import wait_until
from tutorial_controller.ros1.tuning import StallGuard, Tuning, publisher

PAYLOAD = 'x' * 1000        # 1 kB at 1 kHz: the sockets fill in a second or two
SMALL_GUARD = StallGuard(send_timeout=0.0, send_buffer=4096)
SILENCE = 8.0               # wall s a dropped subscriber is watched for a reconnection of its own


class Stallable(object):
    def __init__(self, topic):
        self.lock = threading.Lock()
        self.received = []        # sequence numbers
        self.release = threading.Event()
        self.release.set()
        self.sub = rospy.Subscriber(topic, String, self._on_message, queue_size=None, tcp_nodelay=True)

    def _on_message(self, msg):
        self.release.wait()
        with self.lock:
            self.received.append(int(msg.data.split(' ')[0]))

    def last(self):
        with self.lock:
            return self.received[-1] if self.received else -1


class Publishing(object):
    def __init__(self, topic, reconnect):
        self.pub = publisher(Tuning(True), topic, String, SMALL_GUARD, reconnect=reconnect)
        self.seq = 0
        self._stop = False
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self):
        while not self._stop and not rospy.is_shutdown():
            self.seq += 1
            self.pub.publish(String('%d %s' % (self.seq, PAYLOAD)))
            time.sleep(0.001)

    def stop(self):
        self._stop = True
        self._thread.join(2.0)


class DroppedSubscriber(unittest.TestCase):
    def drop(self, topic, reconnect):
        sub = Stallable(topic)
        pub = Publishing(topic, reconnect)
        self.assertTrue(wait_until(lambda: sub.last() > 0, 20), 'the subscriber never connected')
        sub.release.clear()                                          # the subscriber stops reading
        self.assertTrue(wait_until(lambda: pub.pub.get_num_connections() == 0, 30),
                        'the guard did not drop the stalled subscriber')
        dropped_at = pub.seq
        sub.release.set()                                            # it reads again
        return sub, pub, dropped_at

    def test_1_rospy_does_not_reconnect_by_itself(self):
        sub, pub, dropped_at = self.drop('/reconnect_probe_plain', reconnect=False)
        time.sleep(SILENCE)
        print('without the reconnector: dropped at message %d, %d connections %g s later, last received %d '
              '(%d sent)' % (dropped_at, pub.pub.get_num_connections(), SILENCE, sub.last(), pub.seq))
        self.assertEqual(pub.pub.get_num_connections(), 0)
        self.assertLessEqual(sub.last(), dropped_at)                 # only the backlog arrived
        pub.stop()

    def test_2_the_reconnector_brings_it_back(self):
        sub, pub, dropped_at = self.drop('/reconnect_probe_guarded', reconnect=True)
        start = time.monotonic()
        self.assertTrue(wait_until(lambda: sub.last() > dropped_at + 100, 30),
                        'the dropped subscriber did not come back')
        print('with the reconnector: dropped at message %d, receiving again %.2f s after it read again'
              % (dropped_at, time.monotonic() - start))
        self.assertEqual(pub.pub.get_num_connections(), 1)
        pub.stop()


if __name__ == '__main__':
    rospy.init_node('rospy_reconnect_test')
    rostest.rosrun('tutorial_controller', 'rospy_reconnect', DroppedSubscriber)
