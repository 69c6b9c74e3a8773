"""The topics the Foxglove bridge shows, by controller, with their ROS 1 names (pure); ``ros2_name`` of
``record.topics`` gives an action topic's ROS 2 name (``<action>/_action/status``, ``.../feedback``).
AIR-2's are relative: the bridge runs in the robot's namespace."""
from tutorial_controller.record.topics import ros2_name

ACTIONS = {'pid': '/pid_control', 'fuzzy': '/fuzzy_control', 'air2': 'air2_control'}
SERVO = ('/control/error', '/sensor/encoder/servo')
AIR2 = ('odom', 'ground_truth/odom', 'imu', 'joint_states', 'tank_marker')


def watched(controller, ros_version):
    """The topics shown for ``controller`` ('pid', 'fuzzy', 'air2') on ROS ``ros_version`` (1 or 2)."""
    action = ACTIONS[controller]
    topics = list(AIR2 if controller == 'air2' else SERVO) + [action + '/status', action + '/feedback']
    if ros_version == 2:
        topics = [_relative(ros2_name(_absolute(topic)), topic) for topic in topics]
    return topics


def _absolute(topic):
    return topic if topic.startswith('/') else '/' + topic


def _relative(name, original):
    return name if original.startswith('/') else name[1:]
