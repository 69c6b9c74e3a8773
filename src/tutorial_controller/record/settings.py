"""The recorder node's parameters (pure): the specs both its docs and its start-up read."""
from tutorial_controller.params import Param, one_of
from tutorial_controller.record.bag_writer import STORAGES
from tutorial_controller.record.definitions import DEFAULT_DISTRO, STORES


def _bag_problem(value):
    return None if value.strip() else 'must name the bag folder to write'


def _topics_problem(value):
    names = value.split()
    if not names:
        return 'must name at least one topic'
    bad = [name for name in names if not name.startswith('/')]
    return 'topics must be absolute (start with /): %s' % ', '.join(bad) if bad else None


PARAMS = [
    Param('bag', '', str, _bag_problem, 'the rosbag2 folder to write (must not exist yet)'),
    Param('topics', '', str, _topics_problem, 'the topics to record, absolute, separated by spaces'),
    Param('storage', 'mcap', str, one_of(*STORAGES), "the bag's storage: mcap (rosbag2's default) or sqlite3"),
    Param('distro', DEFAULT_DISTRO, str, one_of(*sorted(STORES)),
          "the ROS 2 distro whose message definitions the bag carries"),
]
