"""/clock for the control thread's ``control.step_waiter.StepWaiter`` on rclpy: ``step_waiter(node,
period_ns, use_sim_time)`` makes the waiter, on sim time with a ``ClockFeed`` that hands it every /clock
message.

/clock comes 1000 times a simulated second and more, and rclpy's executor rebuilds its wait set from every
entity of a node at each message it takes (a server node's action server, parameter services and
subscriptions), so the feed's subscription is on a node of its own (``<server>_clock``, no parameter
services, no rosout), spun by a thread of its own.

The server node's rclpy clock stays on wall time (its ``use_sim_time`` is set back to false, as the
simulators' is: ``ros2.simulator``): rclpy's time source would subscribe /clock a second time, on the same
executor thread. The control, the readings' stamps and the liveness run on the waiter's time, which sees
every /clock message once.
"""
from rclpy.node import Node
from rosgraph_msgs.msg import Clock

from tutorial_controller.control.step_waiter import StepWaiter
from tutorial_controller.ros2 import qos
from tutorial_controller.ros2.node import spin_in_background


def step_waiter(node, period_ns, use_sim_time):
    """The waiter (and, on sim time, its /clock feed on a node of its own)."""
    clock = node.get_clock()
    waiter = StepWaiter(period_ns, use_sim_time, lambda: clock.now().nanoseconds)
    if use_sim_time:
        waiter.feed = ClockFeed(node, waiter)
    return waiter


class ClockFeed(object):
    def __init__(self, node, waiter):
        self._waiter = waiter
        self.node = Node(node.get_name() + '_clock', namespace=node.get_namespace(), context=node.context,
                         start_parameter_services=False, enable_rosout=False)
        self._subscription = self.node.create_subscription(Clock, '/clock', self._on_clock, qos.readings())
        spin_in_background(self.node)

    def _on_clock(self, msg):
        t = msg.clock
        self._waiter.on_clock(t.sec * 1000000000 + t.nanosec)
