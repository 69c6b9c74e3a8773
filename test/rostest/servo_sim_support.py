"""What the servo_sim rostests share: a recorder of /clock and the encoder, and a commander.

Deadlines are the test's own patience, in wall seconds; the data carries ROS (simulated) time.
"""
import functools
import threading
import unittest

import rospy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

import rostest_support

# these tests poll every 2 ms, not the shared 5 ms
wait_until = functools.partial(rostest_support.wait_until, poll=0.002)


class SimProbe(object):
    def __init__(self, clock=True):
        self.lock = threading.Lock()
        self.encoder = []   # (receipt ROS time s, stamp s, name list, position, velocity)
        self.clock = []     # clock s
        self.command = rospy.Publisher('/motor/servo', Float64, queue_size=10)
        rospy.Subscriber('/sensor/encoder/servo', JointState, self._on_encoder, queue_size=1000, tcp_nodelay=True)
        self._clock_sub = None
        if clock:
            self._clock_sub = rospy.Subscriber('/clock', Clock, self._on_clock, queue_size=10000, tcp_nodelay=True)

    def _on_encoder(self, msg):
        with self.lock:
            self.encoder.append((rospy.get_rostime().to_sec(), msg.header.stamp.to_sec(), list(msg.name),
                                 list(msg.position), list(msg.velocity)))

    def _on_clock(self, msg):
        with self.lock:
            self.clock.append(msg.clock.to_sec())

    def wait_for_encoder(self, timeout=20.0):
        ok = wait_until(lambda: self.encoder, timeout)
        # and for our command publisher to be connected to the simulator
        ok = ok and wait_until(lambda: self.command.get_num_connections() > 0, timeout)
        if ok and self._clock_sub is not None:
            # the /clock connection is rospy's time subscriber's, with its queue of 1: a busy test node would
            # lose most ticks; from the first tick heard (the connection is there) it keeps all
            ok = wait_until(lambda: self.clock, timeout)
            rostest_support.receive_every_message(self._clock_sub)
        return ok

    def last(self):
        with self.lock:
            return self.encoder[-1] if self.encoder else None

    def encoder_between(self, start, end):
        """Readings whose stamp is in [start, end) (ROS s)."""
        with self.lock:
            return [e for e in self.encoder if start <= e[1] < end]

    def wait_stamp(self, t, timeout=20.0):
        """Waits until a reading stamped at or after t (ROS s) has arrived."""
        return wait_until(lambda: (self.last() or (0, -1))[1] >= t, timeout)

    def send(self, value):
        self.command.publish(Float64(value))


class SimTestCase(unittest.TestCase):
    """Tests on one SimProbe for the whole class; ``clock`` says whether it records /clock."""
    clock = True

    @classmethod
    def setUpClass(cls):
        cls.probe = SimProbe(clock=cls.clock)
        assert cls.probe.wait_for_encoder(), 'no encoder readings from servo_sim'
