"""/clock, tuned: one wake-up of rospy's receive thread per control step, and the simulator's own clock.

``ClockBatching(tuning, subscriber)``: the kernel wakes rospy's /clock receive thread once ``set_mark(n)``
messages wait (``SO_RCVLOWAT`` on the connection's socket), and rospy deserializes only the last of each
batch (its /clock queue is 1); ``bytes_received()`` counts what the connection read (``stat_bytes``), from
which the owner learns the clock's message period (``control.timing.ClockMessagePeriod``). Plain: every message
wakes the receive thread.

``take_over_clock(tuning)``: for the node that publishes /clock, it need not also receive its own clock (at
rtf 10 that is 10,000 messages a second to deserialize): rospy's /clock subscription of sim time is dropped
and the function that sets this node's ROS time returned. Plain: None, and the node receives its own clock
like any other.
"""
import socket

import rospy.impl.simtime as simtime
import rospy.rostime

from tutorial_controller.ros1.tuning.switch import feature
from tutorial_controller.ros1.tuning.publishers import connection_sockets


BATCHING = 'clock-batching'
TAKE_OVER = 'clock-take-over'
CLOCK_MESSAGE_BYTES = 12           # a serialized rosgraph_msgs/Clock: 4-byte length + secs + nsecs


class ClockBatching(object):
    def __init__(self, tuning, subscriber):
        self.tuning, self._subscriber = tuning, subscriber

    @property
    def on(self):
        return self.tuning.is_on(BATCHING)

    @feature(BATCHING)
    def bytes_received(self):
        return sum(conn.stat_bytes for conn in list(self._subscriber.impl.connections))

    @feature(BATCHING)
    def set_mark(self, messages):
        """The receive thread wakes once ``messages`` /clock messages wait."""
        set_receive_options(self._subscriber, [(socket.SOL_SOCKET, socket.SO_RCVLOWAT,
                                                int(messages) * CLOCK_MESSAGE_BYTES)])


def set_receive_options(subscriber, options):
    """``options`` ((level, name, value), ...) on the sockets of ``subscriber``'s connections."""
    for sock in connection_sockets(subscriber.impl):
        try:
            for level, name, value in options:
                sock.setsockopt(level, name, value)
        except OSError:   # a connection closing under us; a new one starts with the defaults
            pass


@feature(TAKE_OVER)
def take_over_clock(tuning):
    set_rostime = rospy.rostime._set_rostime
    sub = simtime._clock_sub
    if sub is not None:
        sub.unregister()
        simtime._clock_sub = None
    return set_rostime
