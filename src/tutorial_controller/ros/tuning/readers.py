"""Subscribers, tuned: whether a reader is behind, batched reads of a fast topic, raw bytes.

``ReaderBehind(tuning, subscriber)``: ``behind()`` is true while the subscriber's reader thread holds a
message it has not handed to the callbacks yet: bytes still in the kernel's socket (``FIONREAD``), or bytes
rospy has read on a connection (``stat_bytes``, counted right after each ``recv``) beyond those it had read
when that connection's last message reached the callbacks (which closes the window between rospy's
``recv`` and the callback, where a reader that lost the CPU holds the reading while the socket is empty).
A connection that has delivered nothing yet is judged on its socket alone. Such a sensor is not silent:
its reader is only behind. Plain: never behind.

``receive_batch(tuning, subscriber, size, timeout)``: the kernel wakes the receive thread once ``size`` bytes
wait (``SO_RCVLOWAT``) or ``timeout`` s after it began waiting (``SO_RCVTIMEO``); rospy's ``recv_buff`` takes
an empty timed-out read as "nothing yet" (a unit test checks it). Plain: a wake-up per message.

``raw_bytes(tuning, any_msg)``: the serialized bytes a ``rospy.AnyMsg`` subscriber received, or None (plain:
subscribe the typed message instead).
"""
import fcntl
import socket
import struct
import termios

from tutorial_controller.ros.tuning.clock import set_receive_options
from tutorial_controller.ros.tuning.door import feature
from tutorial_controller.ros.tuning.publishers import connection_sockets

IN_FLIGHT = 'reader-behind'
BATCHED_READS = 'batched-reads'
RAW = 'raw-reads'


class ReaderBehind(object):
    def __init__(self, tuning, subscriber):
        self.tuning, self._subscriber = tuning, subscriber
        self._delivered = {}   # connection -> its stat_bytes when its last message reached the callbacks
        self._listen()

    @feature(IN_FLIGHT)
    def _listen(self):   # called after the callbacks registered before it, in rospy's reader thread
        self._subscriber.impl.add_callback(self._on_message, None)

    @feature(IN_FLIGHT)
    def _on_message(self, msg, _args=None):
        header = getattr(msg, '_connection_header', None)   # the delivering connection's own header dict
        self._delivered = {conn: conn.stat_bytes if conn.header is header else self._delivered.get(conn)
                           for conn in list(self._subscriber.impl.connections)}

    @feature(IN_FLIGHT, fallback=False)
    def behind(self):
        delivered = self._delivered
        for conn in list(self._subscriber.impl.connections):
            mark = delivered.get(conn)
            if mark is not None and conn.stat_bytes > mark:
                return True
        return bytes_waiting(self._subscriber) > 0


def bytes_waiting(subscriber):
    """Bytes received by the kernel on ``subscriber``'s connections that rospy has not read yet."""
    total = 0
    for sock in connection_sockets(subscriber.impl):
        try:
            total += struct.unpack('i', fcntl.ioctl(sock.fileno(), termios.FIONREAD, b'\0\0\0\0'))[0]
        except (OSError, ValueError):   # a connection closing under us
            pass
    return total


@feature(BATCHED_READS)
def receive_batch(tuning, subscriber, size, timeout):
    seconds = int(timeout)
    timeval = struct.pack('ll', seconds, int((timeout - seconds) * 1e6))
    set_receive_options(subscriber, [(socket.SOL_SOCKET, socket.SO_RCVTIMEO, timeval),
                                     (socket.SOL_SOCKET, socket.SO_RCVLOWAT, int(size))])


@feature(RAW)
def raw_bytes(tuning, any_msg):
    return any_msg._buff
