"""The control thread's alarm clock on rclpy: ``control.step_alarm.StepAlarm`` on the node's own /clock
subscription (sim time) or the node's clock (wall time).

/clock comes 1000 times a simulated second and more; rclpy's executor rebuilds its wait set from every
entity of a node at each message it takes (a server node's action server, parameter services and
subscriptions), so on the server's node /clock would wait behind everything else and its steps come in
bursts, some skipped (docs/benchmarks.md, ROS 2 against ROS 1). The subscription is on a node of its own (``<server>_clock``,
no parameter services, no rosout), spun by a thread of its own.

The server node's rclpy clock stays on wall time (its ``use_sim_time`` is set back to false, as the
simulators' is: ``ros2.simulator``): rclpy's time source would subscribe /clock a second time, on the same
executor thread, 1000 messages a second and more. The control, the readings' stamps and the liveness run on
this clock, which sees every /clock message once.
"""
from rclpy.node import Node
from rosgraph_msgs.msg import Clock

from tutorial_controller.control.step_alarm import StepAlarm
from tutorial_controller.ros2 import qos
from tutorial_controller.ros2.node import spin_in_background


class Ros2StepClock(StepAlarm):
    def __init__(self, node, period_ns, use_sim_time):
        clock = node.get_clock()
        StepAlarm.__init__(self, period_ns, use_sim_time, lambda: clock.now().nanoseconds)
        self._subscription = None
        if use_sim_time:
            self.clock_node = Node(node.get_name() + '_clock', namespace=node.get_namespace(), context=node.context,
                                   start_parameter_services=False, enable_rosout=False)
            self._subscription = self.clock_node.create_subscription(Clock, '/clock', self._on_clock, qos.readings())
            spin_in_background(self.clock_node)

    def _on_clock(self, msg):
        t = msg.clock
        self.on_clock(t.sec * 1000000000 + t.nanosec)
