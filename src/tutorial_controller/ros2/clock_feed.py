"""/clock for the control thread on rclpy: ``step_waiter(node, period_ns, use_sim_time, tuned)`` makes the
waiter the control loop runs on.

On sim time the control thread takes /clock itself (``control.pulled_waiter.PulledStepWaiter``): no Python
callback runs per /clock message, which on rclpy is the cost of a server (1000 a simulated second and more;
an executor rebuilds its wait set at each). The subscription is KEEP_LAST 1 and best effort (a reliable or a
best-effort /clock writer serves it), on a node of its own (``<server>_clock``: no parameter services, no
rosout) that no executor spins, so that nothing else takes its messages. Its source is

- ``WaitSetClockSource`` (``~transport_tuning`` true, on the rclpy versions ``ros2.tuning`` was read
  against): an rcl wait set over the subscription and a guard condition, and the take, from any thread;
- ``ExecutorClockSource`` (public API only): an executor of the clock node alone, spun by the control thread
  (``spin_once``), woken by a guard condition; a receive thread stamps its readings with the last time the
  control thread took.

The server node's rclpy clock stays on wall time (its ``use_sim_time`` is set back to false, as the
simulators' is: ``ros2.simulator``): rclpy's time source would subscribe /clock a second time. The control,
the readings' stamps and the liveness run on the waiter's time. On wall time the waiter is
``control.step_waiter.StepWaiter`` on the node's clock.
"""
import threading

from rclpy.executors import SingleThreadedExecutor
from rclpy.guard_condition import GuardCondition
from rclpy.node import Node
from rosgraph_msgs.msg import Clock

from tutorial_controller.control.pulled_waiter import PulledStepWaiter
from tutorial_controller.control.step_waiter import StepWaiter
from tutorial_controller.ros2 import qos, tuning


def step_waiter(node, period_ns, use_sim_time, tuned=True):
    """The control thread's waiter; on sim time with its /clock source (``waiter.source``)."""
    if not use_sim_time:
        clock = node.get_clock()
        return StepWaiter(period_ns, False, lambda: clock.now().nanoseconds)
    clock_node = Node(node.get_name() + '_clock', namespace=node.get_namespace(), context=node.context,
                      start_parameter_services=False, enable_rosout=False)
    if tuned and tuning.EXTENSION is None:
        node.get_logger().warning('transport_tuning: %s; /clock on public API only' % tuning.WHY_NOT)
    if tuned and tuning.EXTENSION is not None:
        source = WaitSetClockSource(clock_node)
    else:
        source = ExecutorClockSource(clock_node)
    waiter = PulledStepWaiter(period_ns, source)
    waiter.source = source
    return waiter


def nanoseconds(msg):
    return msg.clock.sec * 1000000000 + msg.clock.nanosec


class WaitSetClockSource(object):
    from_any_thread = True

    def __init__(self, clock_node):
        self.node = clock_node
        # the callback never runs: no executor spins this node
        self._subscription = clock_node.create_subscription(Clock, '/clock', lambda msg: None, qos.clock_in())
        self._guard = GuardCondition(None, None, context=clock_node.context)
        self._wait_set = tuning.TakeWaitSet(clock_node.context, self._subscription, self._guard)

    def take(self):
        msg = self._wait_set.take()
        return None if msg is None else nanoseconds(msg)

    def block(self, timeout_s, for_message):
        self._wait_set.wait(max(0, int(timeout_s * 1e9)), for_message)

    def trigger(self):
        self._guard.trigger()


class ExecutorClockSource(object):
    from_any_thread = False

    def __init__(self, clock_node):
        self.node = clock_node
        self._newest = None
        self._subscription = clock_node.create_subscription(Clock, '/clock', self._on_clock, qos.clock_in())
        self._guard = clock_node.create_guard_condition(lambda: None)
        self._triggered = threading.Event()
        self._executor = SingleThreadedExecutor(context=clock_node.context)
        self._executor.add_node(clock_node)

    def _on_clock(self, msg):   # in the control thread's spin_once
        self._newest = nanoseconds(msg)

    def take(self):
        self._executor.spin_once(timeout_sec=0.0)
        newest, self._newest = self._newest, None
        return newest

    def block(self, timeout_s, for_message):
        if for_message:
            self._executor.spin_once(timeout_sec=max(0.0, timeout_s))
        else:
            self._triggered.wait(max(0.0, timeout_s))
        self._triggered.clear()

    def trigger(self):
        self._triggered.set()
        self._guard.trigger()
