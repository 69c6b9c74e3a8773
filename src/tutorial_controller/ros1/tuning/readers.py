"""Subscribers, tuned: batched reads of a fast topic, raw bytes.

``receive_batch(tuning, subscriber, size, timeout)``: the kernel wakes the receive thread once ``size`` bytes
wait (``SO_RCVLOWAT``) or ``timeout`` s after it began waiting (``SO_RCVTIMEO``); rospy's ``recv_buff`` takes
an empty timed-out read as "nothing yet" (a unit test checks it). Plain: a wake-up per message.

``raw_bytes(tuning, any_msg)``: the serialized bytes a ``rospy.AnyMsg`` subscriber received, or None (plain:
subscribe the typed message instead).
"""
import socket
import struct

from tutorial_controller.ros1.tuning.clock import set_receive_options
from tutorial_controller.ros1.tuning.switch import feature


BATCHED_READS = 'batched-reads'
RAW = 'raw-reads'


@feature(BATCHED_READS)
def receive_batch(tuning, subscriber, size, timeout):
    seconds = int(timeout)
    timeval = struct.pack('ll', seconds, int((timeout - seconds) * 1e6))
    set_receive_options(subscriber, [(socket.SOL_SOCKET, socket.SO_RCVTIMEO, timeval),
                                     (socket.SOL_SOCKET, socket.SO_RCVLOWAT, int(size))])


@feature(RAW)
def raw_bytes(tuning, any_msg):
    return any_msg._buff
