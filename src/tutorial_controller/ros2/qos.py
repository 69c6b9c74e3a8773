"""The package's QoS profiles on ROS 2, each the counterpart of what the ROS 1 nodes do on TCPROS.

Reliable KEEP_LAST writers never block on a slow reader (Fast DDS drops the oldest sample from the
history), so a simulator's loop does not wait on another process, as the rule for its loop asks.
"""
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy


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


def latched():
    """A message sent once for late joiners too (ROS 1's ``latch=True``)."""
    return QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
