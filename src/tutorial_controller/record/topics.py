"""The topics a scenario records: the ``rosbag record`` line of its ROS 1 launch file, and the same run's
topics by their ROS 2 names (pure).

On ROS 2 an action's feedback and status are topics under ``<action>/_action/`` (rosbag2 records them by
those names); its goals and results travel over services, which are not topics, so the ROS 2 bag has no
``<action>/goal`` or ``<action>/result``: the status array has every goal's id, stamp and state, and the
servo's set-point is ``/control/error``'s x.
"""
import re
import shlex
from xml.etree import ElementTree

from tutorial_controller.resources import package_file

ACTION_TOPIC = re.compile(r'^(?P<action>/.+)/(?P<part>goal|result|feedback|status)$')
SERVICE_PARTS = ('goal', 'result')   # ROS 2 actions carry these over services


def ros1_topics(launch_file):
    """The topics of the launch file's ``rosbag record`` node, in its order (its options skipped)."""
    root = ElementTree.parse(package_file('launch', launch_file)).getroot()
    records = [node for node in root.iter('node') if node.get('pkg') == 'rosbag' and node.get('type') == 'record']
    if len(records) != 1:
        raise ValueError('%s: expected one rosbag record node, found %d' % (launch_file, len(records)))
    words = shlex.split(records[0].get('args', ''))
    topics, skip = [], False
    for word in words:
        if skip:
            skip = False
        elif word in ('-O', '-o', '--output-name', '--output-prefix'):
            skip = True
        elif word.startswith('/'):
            topics.append(word)
    return topics


def ros2_name(topic):
    """The ROS 2 topic of a ROS 1 one, or None when ROS 2 carries it over a service."""
    match = ACTION_TOPIC.match(topic)
    if not match:
        return topic
    if match.group('part') in SERVICE_PARTS:
        return None
    return '%s/_action/%s' % (match.group('action'), match.group('part'))


def ros2_topics(launch_file):
    """The ROS 2 topics that record what the launch file's ``rosbag record`` records."""
    return [name for name in map(ros2_name, ros1_topics(launch_file)) if name is not None]
