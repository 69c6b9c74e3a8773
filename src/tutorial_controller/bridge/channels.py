"""The topics the Foxglove bridge shows, by controller, with their ROS 1 names (pure); ``ros2_name`` of
``record.topics`` gives an action topic's ROS 2 name (``<action>/_action/status``, ``.../feedback``).
AIR-2's are relative: the bridge runs in the robot's namespace. ``ros1_types`` gives each topic's ROS 1
message type, known before any message comes, so that a ROS 1 bridge advertises its channels as it
subscribes (a client connecting before the first goal sees every topic, those of a goal included)."""
from tutorial_controller.record.topics import ros2_name

ACTIONS = {'pid': '/pid_control', 'fuzzy': '/fuzzy_control', 'air2': 'air2_control'}
SERVO = ('/control/error', '/sensor/encoder/servo')
AIR2 = ('odom', 'ground_truth/odom', 'imu', 'joint_states', 'tank_marker')
ACTION_TYPES = {'pid': 'tutorial_controller/Tutorial', 'fuzzy': 'tutorial_controller/FuzzyControl',
                'air2': 'tutorial_controller/MotionControl'}
TOPIC_TYPES = {'/control/error': 'geometry_msgs/Vector3', '/sensor/encoder/servo': 'sensor_msgs/JointState',
               'odom': 'nav_msgs/Odometry', 'ground_truth/odom': 'nav_msgs/Odometry', 'imu': 'sensor_msgs/Imu',
               'joint_states': 'sensor_msgs/JointState', 'tank_marker': 'visualization_msgs/Marker'}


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


def ros1_types(controller):
    """``watched(controller, 1)``'s topics with their ROS 1 message types, in that order."""
    action = ACTIONS[controller]
    types = dict(TOPIC_TYPES, **{action + '/status': 'actionlib_msgs/GoalStatusArray',
                                 action + '/feedback': ACTION_TYPES[controller] + 'ActionFeedback'})
    return [(topic, types[topic]) for topic in watched(controller, 1)]
