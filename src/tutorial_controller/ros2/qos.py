"""The package's QoS profiles on ROS 2, each the counterpart of what the ROS 1 nodes do on TCPROS.

Reliable KEEP_LAST writers never block on a slow reader (Fast DDS drops the oldest sample from the
history), so a simulator's loop does not wait on another process, as the rule for its loop asks.
"""
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy, qos_profile_action_status_default


def commands():
    """Actuator commands: the latest one counts (ROS 1's ``queue_size=1``)."""
    return QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)


def sent_commands():
    """A controller's command writer: the actuator's reader keeps the latest (``commands``), and a recorder
    that falls behind for a while still gets every one (a depth-1 writer replaces a sample not yet
    acknowledged)."""
    return QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)


def readings():
    """Sensor readings and /clock: reliable, so that a listener that keeps up sees every one (rclpy's own
    /clock subscription is best effort, which a reliable writer also serves)."""
    return QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)


def sensor_in(depth=1):
    """A controller's or the odometry's sensor subscription: best effort, which a reliable writer serves
    as well as a best-effort one (the sensor-data profile of most ROS 2 drivers); a reliable reader would
    never match the latter. ``depth``: readings kept unread (1: the latest counts)."""
    return QoSProfile(depth=depth, reliability=ReliabilityPolicy.BEST_EFFORT)


def clock_in():
    """The control thread's /clock subscription: the newest message only, from any /clock writer."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.BEST_EFFORT)


# Requests and answers of an action's goal, cancel and result services, kept until taken on both sides: a
# goal storm of several clients puts hundreds in flight at once, and a client's reader holds the answers to
# every client of the server (services answer on one topic), so each side keeps them all.
ACTION_SERVICE_DEPTH = 1000


def action_services():
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=ACTION_SERVICE_DEPTH,
                      reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)


def action_server_qos():
    """The keyword arguments of an ``rclpy.action.ActionServer`` (the client's: ``action_client_qos``)."""
    return dict(goal_service_qos_profile=action_services(), result_service_qos_profile=action_services(),
                cancel_service_qos_profile=action_services(), feedback_pub_qos_profile=QoSProfile(depth=10),
                status_pub_qos_profile=qos_profile_action_status_default)


def action_client_qos():
    return dict(goal_service_qos_profile=action_services(), result_service_qos_profile=action_services(),
                cancel_service_qos_profile=action_services(), feedback_sub_qos_profile=QoSProfile(depth=10),
                status_sub_qos_profile=qos_profile_action_status_default)


def latched():
    """A message sent once for late joiners too (ROS 1's ``latch=True``)."""
    return QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
