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

A server's sensor (``sensor_reader``) is taken the same way on the tuned path: the control thread takes its
newest message before each step from a subscription on the clock node, so that the executor, which
rebuilds its wait set over the action server and the parameter services at each wake-up, runs for the
goals alone (the cost of a 100 Hz encoder taken by the executor was most of a server's CPU). Each reading
is stamped with its arrival (DDS's receive time, carried back onto ROS time by the clock's pace), not with
when it was taken. Elsewhere (public API, wall time) the executor takes it with a callback.

The server node's rclpy clock stays on wall time (its ``use_sim_time`` is set back to false, as the
simulators' is: ``ros2.simulator``): rclpy's time source would subscribe /clock a second time. The control,
the readings' stamps and the liveness run on the waiter's time. On wall time the waiter is
``control.step_waiter.StepWaiter`` on the node's clock.
"""
import struct
import threading
import time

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
        waiter = StepWaiter(period_ns, False, lambda: clock.now().nanoseconds)
        waiter.path = 'wall time'
        return waiter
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
    waiter.path = source.path
    return waiter


def sensor_reader(node, waiter, msg_type, topic, on_message):
    """``on_message(msg, arrived_s, arrived_wall)`` for the messages of ``topic`` (``qos.sensor_in``): the
    ROS time and the ``time.monotonic`` time it came in. Returns ``take()``, for the control thread before
    each step: on the tuned path it takes the newest message; elsewhere the executor delivers on ``node``
    and ``take`` does nothing."""
    source = getattr(waiter, 'source', None)
    if getattr(source, 'takes_sensors', False):
        return PulledSensor(source.node, waiter, msg_type, topic, on_message).take

    def delivered(msg):
        on_message(msg, waiter.time_s(), time.monotonic())
    node.create_subscription(msg_type, topic, delivered, qos.sensor_in())
    return lambda: None


class PulledSensor(object):
    """A sensor subscription on the clock node (no executor spins it), taken by the control thread."""

    def __init__(self, clock_node, waiter, msg_type, topic, on_message):
        self._waiter = waiter
        self._on_message = on_message
        self._subscription = clock_node.create_subscription(msg_type, topic, lambda msg: None, qos.sensor_in())
        self._taker = tuning.Taker(self._subscription)

    def take(self):
        """The newest message, if one came since the last take (the subscription keeps one)."""
        taken = self._taker.take()
        if taken is None:
            return
        msg, received_ns = taken
        # how long it waited to be taken (DDS's receive time is the system clock's), 0 if not said
        waited = max(0.0, (time.time_ns() - received_ns) / 1e9) if received_ns else 0.0
        pace = self._waiter.pace() or 1.0
        self._on_message(msg, self._waiter.time_s() - waited * pace, time.monotonic() - waited)


def nanoseconds(msg):
    return msg.clock.sec * 1000000000 + msg.clock.nanosec


def cdr_clock_ns(data):
    """The time (ns) of a serialized rosgraph_msgs/Clock: the CDR encapsulation header (its second byte's
    low bit: little endian), then builtin_interfaces/Time's int32 sec and uint32 nanosec."""
    sec, nanosec = struct.unpack_from('<iI' if data[1] & 1 else '>iI', data, 4)
    return sec * 1000000000 + nanosec


class WaitSetClockSource(object):
    from_any_thread = True
    takes_sensors = True
    path = '/clock and sensors taken by the control thread (transport tuning)'   # the server's ready line

    def __init__(self, clock_node):
        self.node = clock_node
        # the callback never runs: no executor spins this node. Taken serialized: the 8 bytes of a time are
        # read directly, where a message object costs a Python constructor per /clock message
        self._subscription = clock_node.create_subscription(Clock, '/clock', lambda msg: None, qos.clock_in(),
                                                            raw=True)
        self._guard = GuardCondition(None, None, context=clock_node.context)
        self._wait_set = tuning.TakeWaitSet(clock_node.context, self._subscription, self._guard)

    def take(self):
        data = self._wait_set.take()
        return None if data is None else cdr_clock_ns(data)

    def block(self, timeout_s, for_message):
        self._wait_set.wait(max(0, int(timeout_s * 1e9)), for_message)

    def trigger(self):
        self._guard.trigger()


class ExecutorClockSource(object):
    from_any_thread = False
    takes_sensors = False
    path = '/clock taken by the control thread (public API)'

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
