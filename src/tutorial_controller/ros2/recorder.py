"""Node ``recorder`` on rclpy: a run kept as a rosbag2 folder (MCAP storage by default), what ``ros2 bag
record`` does, for the wheels that have no rosbag2::

    python -m tutorial_controller.ros2.recorder --ros-args -p bag:=/tmp/run -p use_sim_time:=true \\
        -p topics:='/cmd_pos /control/error /pid_control/_action/feedback /pid_control/_action/status'

``ros2.launch`` starts it with ``record:=true`` (``bag:=``), on the topics of the launch file's ``rosbag
record`` (``record.topics``). Each topic is subscribed once a publisher of it shows in the graph (looked
for twice a second), raw: the callback hands the CDR bytes, its ROS time and the publisher's sequence
number to ``record.bag_writer.BagWriter``, whose own thread writes the bag. The bag's connections carry
the types' definitions (``record.definitions``: the package's action types included) and hashes, so
rosbag2 (Jazzy, Kilted), Foxglove and rosbags decode it. On SIGINT/SIGTERM the queue is written, the
counts go into the bag's metadata, the bag is closed, and one line says what was recorded.

:ROS Parameters:
    ``use_sim_time`` (bool, false): ROS 2's own switch; true stamps the messages with /clock's time.
"""
import sys

from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from tutorial_controller.params import ParamError, documented
from tutorial_controller.record.bag_writer import BagWriter
from tutorial_controller.record.definitions import message_definition, typestore
from tutorial_controller.record.settings import PARAMS
from tutorial_controller.ros2.node import (STOP, bad_parameter, exit_now, finish, spin_in_background, start,
                                           wait_until_stopped)
from tutorial_controller.ros2.message_types import message_class, type_hash_text
from tutorial_controller.ros2.params import declare

if __doc__:   # absent under python -OO
    __doc__ += documented(PARAMS)

LOOK_PERIOD_S = 0.5     # wall s between two looks at the graph for topics not subscribed yet
STOP_DEADLINE_S = 4.0   # wall s from the stop signal to the exit, at the latest (the queue written first; within the launcher's STOP_S)
HISTORY = 1000          # messages a reader keeps while its executor is busy


class Recorder(object):
    """The node's subscriptions into one ``BagWriter`` (see the module docstring)."""

    def __init__(self, node, settings):
        self.node = node
        self.store = typestore(settings['distro'])
        self.writer = BagWriter(settings['bag'], settings['storage'])   # FileExistsError: the folder is there
        self.waiting = list(dict.fromkeys(settings['topics'].split()))
        self.subscriptions = {}
        self._clock = node.get_clock()
        self._timer = node.create_timer(LOOK_PERIOD_S, self.look)

    def look(self):
        """Subscribes the topics whose publishers have appeared."""
        for topic in list(self.waiting):
            infos = self.node.get_publishers_info_by_topic(topic)
            if not infos:
                continue
            typename = infos[0].topic_type
            try:
                msg_class = message_class(typename)
                definition = message_definition(typename, self.store)
            except (ImportError, AttributeError, ValueError) as error:
                self.node.get_logger().error('%s (%s) not recorded: %s' % (topic, typename, error))
                self.waiting.remove(topic)
                continue
            latched = any(info.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for info in infos)
            profile = QoSProfile(depth=HISTORY, reliability=ReliabilityPolicy.RELIABLE,
                                 durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)
            self.writer.add_topic(topic, typename, definition, type_hash_text(infos[0]))
            self.subscriptions[topic] = self.node.create_subscription(
                msg_class, topic, self._callback(topic), profile, raw=True)
            self.waiting.remove(topic)
            self.node.get_logger().info('recording %s (%s)' % (topic, typename))

    def _callback(self, topic):
        put, now = self.writer.put, self._clock.now

        def on_message(data, info):
            gid = info.get('publisher_gid')
            put(topic, data, now().nanoseconds, info.get('publication_sequence_number'),
                bytes(gid['data']) if isinstance(gid, dict) and 'data' in gid else None)
        return on_message

    def close(self):
        self._timer.cancel()
        self.writer.close()
        counts = self.writer.counts()
        gaps = self.writer.gaps()
        written = sum(c['written'] for c in counts.values())
        lost = sum(gaps.values()) + sum(c['dropped'] for c in counts.values())
        self.node.get_logger().info('recorded %d messages on %d topics to %s (%d missed)%s' % (
            written, len(counts), self.writer.path, lost,
            '; never published: %s' % ', '.join(self.waiting) if self.waiting else ''))


def main(argv=None):
    node = start('recorder', argv)
    STOP.install(STOP_DEADLINE_S)
    try:
        recorder = Recorder(node, declare(node, PARAMS))
    except (ParamError, ValueError, OSError) as error:   # FileExistsError included
        bad_parameter(node, error)
    spinner = spin_in_background(node)
    try:
        wait_until_stopped(node)
    finally:
        spinner.stop()     # no message comes in once the bag is closed: each one taken is written
        recorder.close()
        finish(node)
    exit_now()


if __name__ == '__main__':
    main(sys.argv)
