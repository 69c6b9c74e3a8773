"""ROS 2 message definitions as a bag and a Foxglove channel carry them (pure): the ``ros2msg`` text of a
type with its dependencies after it (``MSG: pkg/Name`` sections between lines of '='), which rosbag2,
Foxglove and rosbags decode CDR messages by.

The standard types come from rosbags' type store of the distro (``STORES``); the package's own action types
(the topics ``<action>/_action/feedback`` carry ``<Action>_FeedbackMessage``) are built from the
repository's action/*.action, the files the interface package is generated from, so a bag decodes without
the interface package installed.
"""
import os

from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from tutorial_controller.resources import package_file

INTERFACES = 'tutorial_controller_interfaces'
STORES = {'jazzy': Stores.ROS2_JAZZY, 'kilted': Stores.ROS2_KILTED}
DEFAULT_DISTRO = 'kilted'
PARTS = ('Goal', 'Result', 'Feedback')
SEPARATOR = '=' * 80


def action_names():
    """The package's actions (action/*.action), e.g. ['FuzzyControl', 'MotionControl', 'Tutorial']."""
    return sorted(name[:-len('.action')] for name in os.listdir(package_file('action')) if name.endswith('.action'))


def action_parts(action):
    """{'Goal': text, 'Result': text, 'Feedback': text} of ``action/<action>.action``, comments kept."""
    with open(package_file('action', action + '.action')) as stream:
        sections = stream.read().split('\n---\n')
    if len(sections) != 3:
        raise ValueError('action/%s.action: expected goal, result and feedback between two ---' % action)
    return dict(zip(PARTS, (section.strip('\n') + '\n' for section in sections)))


def _action_type(action, part):
    return '%s/action/%s_%s' % (INTERFACES, action, part)


def _short(typename):
    """``pkg/Name`` of ``pkg/msg/Name`` or ``pkg/action/Name``, as definitions name the types they use."""
    package, _, name = typename.split('/')
    return '%s/%s' % (package, name)


def own_types():
    """rosbags type definitions of the package's action parts and their feedback messages."""
    types = {}
    for action in action_names():
        parts = action_parts(action)
        for part in PARTS:
            types.update(get_types_from_msg(parts[part], _action_type(action, part)))
        types.update(get_types_from_msg('unique_identifier_msgs/msg/UUID goal_id\n%s feedback\n'
                                        % _action_type(action, 'Feedback'), _action_type(action, 'FeedbackMessage')))
    return types


def typestore(distro=DEFAULT_DISTRO):
    """rosbags' type store of ``distro`` ('jazzy' or 'kilted') with the package's action types."""
    if distro not in STORES:
        raise ValueError('no type store for ROS 2 %r (have: %s)' % (distro, ', '.join(sorted(STORES))))
    store = get_typestore(STORES[distro])
    store.register(own_types())
    return store


def message_definition(typename, store):
    """The ``ros2msg`` definition of ``typename`` (``pkg/msg/Name``, or one of the package's action types)."""
    if '/msg/' in typename:
        return store.generate_msgdef(typename, ros_version=2)[0]
    package, kind, name = typename.split('/')
    action, _, part = name.rpartition('_')
    if package != INTERFACES or kind != 'action' or action not in action_names():
        raise ValueError('no definition for %s' % typename)
    parts = action_parts(action)
    if part in PARTS:
        return parts[part]
    if part != 'FeedbackMessage':
        raise ValueError('no definition for %s' % typename)
    feedback = _action_type(action, 'Feedback')
    uuid = store.generate_msgdef('unique_identifier_msgs/msg/UUID', ros_version=2)[0]
    return '\n'.join(['unique_identifier_msgs/UUID goal_id', '%s feedback' % _short(feedback), SEPARATOR,
                      'MSG: unique_identifier_msgs/UUID', uuid.rstrip('\n'), SEPARATOR,
                      'MSG: %s' % _short(feedback), parts['Feedback'].rstrip('\n')]) + '\n'
