"""The control thread's /clock and sensor takes (``ros2.clock_feed``) on this rclpy: a serialized Clock read
as rclpy's own serializer writes it; the rclpy internals ``ros2.tuning`` uses are there on the pinned
versions of both distributions."""
import os
import re

import pytest
from rclpy.serialization import serialize_message
from rosgraph_msgs.msg import Clock

from tutorial_controller.ros2 import tuning
from tutorial_controller.ros2.clock_feed import cdr_clock_ns

ROOT = os.path.join(os.path.dirname(__file__), '..', '..')


@pytest.mark.parametrize('sec, nanosec', [(0, 0), (1, 999999999), (1767225600, 123456789), (2 ** 31 - 1, 5),
                                          (-3, 7)])
def test_a_serialized_clock_reads_as_its_time(sec, nanosec):
    message = Clock()
    message.clock.sec, message.clock.nanosec = sec, nanosec
    assert cdr_clock_ns(serialize_message(message)) == sec * 1000000000 + nanosec


def test_a_big_endian_clock_reads_as_its_time():
    data = bytes([0, 0, 0, 0]) + (12).to_bytes(4, 'big') + (34).to_bytes(4, 'big')
    assert cdr_clock_ns(data) == 12 * 1000000000 + 34


@pytest.mark.parametrize('distro', ['jazzy', 'kilted'])
def test_the_pinned_rclpy_of_each_distribution_is_one_the_internals_were_read_against(distro):
    with open(os.path.join(ROOT, 'requirements-ros2-%s.txt' % distro)) as f:
        pins = re.findall(r'^ros-rclpy==(\S+)', f.read(), re.M)
    assert pins, 'requirements-ros2-%s.txt pins no ros-rclpy' % distro
    assert pins[0].startswith(tuning.SERIES_READ), (distro, pins[0], tuning.SERIES_READ)


def test_the_internals_are_there_on_this_rclpy():
    assert tuning.WHY_NOT is None and tuning.EXTENSION is not None, tuning.WHY_NOT
