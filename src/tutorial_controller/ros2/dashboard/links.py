"""What both ROS 2 sides of the dashboard share with the graph: subscriptions held while a page is open,
an action's client with the goal log its status topic feeds, the PID's gains as the server's parameters.
Callbacks only hand their data to the pure models (``dashboard.model``); the panels read those.

What differs from ROS 1: an action's goals and results travel over services, so the goal log hears of a
goal from its status array (id, stamp, state) and of its target only when this page sent it; a ROS 2
status has no text; the status is sent on changes only, so the server counts as up while the action's
services and topics are matched (``server_is_ready``) rather than while a 5 Hz status is heard.
"""
import threading

from action_msgs.msg import GoalStatusArray
from action_msgs.srv import CancelGoal
from rcl_interfaces.msg import ParameterEvent
from rclpy.action import ActionClient
from rclpy.parameter import parameter_value_to_python
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_action_status_default

from tutorial_controller.bridge.gains import SPECS
from tutorial_controller.dashboard import validation
from tutorial_controller.dashboard.model import ROS2_STATE_NAMES, GoalLog
from tutorial_controller.dashboard.panels import Goals
from tutorial_controller.dashboard.robot_page import Subscription
from tutorial_controller.ros2.goal_client import send_goal
from tutorial_controller.ros2.node import nanoseconds
from tutorial_controller.ros2.server_parameters import ServerParameters
from tutorial_controller.servo.pid_params import GAINS


def goal_key(uuid):
    """A ROS 2 goal id (16 bytes) as the goal log's key."""
    return bytes(bytearray(uuid)).hex()


class HeldSubscriptions(object):
    """``robot_page.Subscription``s created on ``start`` and destroyed on ``stop``, each reliable and its
    ``queue_size`` deep unless ``profiles`` (topic -> QoSProfile) gives its topic one of its own (an
    action's status: the profile its server publishes it with)."""

    def __init__(self, node, specs, profiles=None):
        self.node, self._specs, self._subs = node, list(specs), []
        self._profiles = dict(profiles or {})

    def _profile(self, spec):
        return self._profiles.get(spec.topic) or QoSProfile(depth=spec.queue_size,
                                                            reliability=ReliabilityPolicy.RELIABLE)

    def start(self):
        if not self._subs:
            self._subs = [self.node.create_subscription(spec.msg_class, spec.topic, spec.callback,
                                                        self._profile(spec)) for spec in self._specs]

    def stop(self):
        for sub in self._subs:
            self.node.destroy_subscription(sub)
        self._subs = []


class ActionLink(object):
    """An action's client (it sends and cancels) and the goal log: the goals this page sent with their
    targets, every goal's state from the server's status array, whoever sent it."""

    def __init__(self, node, action, action_type, target_of):
        self.node = node
        self.name = node.resolve_topic_name(action)
        self.client = ActionClient(node, action_type, action)
        # a cancel request with no goal id and no stamp cancels every goal of the server
        self._cancel = node.create_client(CancelGoal, action + '/_action/cancel_goal')
        self.goals = GoalLog()
        self.changed = threading.Event()
        self._target_of = target_of
        self.subscriptions = [Subscription(self.name + '/_action/status', GoalStatusArray, self._on_status, 1)]
        self.profiles = {self.name + '/_action/status': qos_profile_action_status_default}

    def _on_status(self, msg):
        if self.goals.on_status([(goal_key(s.goal_info.goal_id.uuid), ROS2_STATE_NAMES.get(s.status, str(s.status)), '')
                                 for s in msg.status_list]):
            self.changed.set()

    def server_up(self):
        return self.client.server_is_ready()

    def panel(self):
        return Goals(self.goals, self.changed, self.server_up)

    def send(self, goal):
        """Blocking (the goal's answer): run off the web server's loop."""
        handle = send_goal(self.client, goal, self.node.executor)
        if handle is None:
            raise validation.InputError('the server %s did not answer the goal' % self.name)
        if not handle.accepted:
            raise validation.InputError('the server %s rejected the goal' % self.name)
        self.goals.on_goal(goal_key(handle.goal_id.uuid), nanoseconds(handle.stamp) / 1e9, self._target_of(goal))
        self.changed.set()

    def cancel(self, _request=None):
        if not self._cancel.service_is_ready():
            raise validation.InputError('the server %s has no cancel service up' % self.name)
        self._cancel.call_async(CancelGoal.Request())
        return 'cancel sent'


class GainsLink(object):
    """The PID's kp/ki/kd as the server's parameters: what it reports (read once its services are up,
    then every change its /parameter_events announces, whoever made it), and the ranges of their specs."""

    def __init__(self, node, server):
        self.node, self.parameters = node, ServerParameters(node, server)
        self.server = node.resolve_topic_name(server) if not server.startswith('/') else server
        self.reported = None
        self.ranges = {name: tuple(float(b) for b in SPECS[name].bounds) for name in GAINS}
        self.changed = threading.Event()
        self._events = node.create_subscription(ParameterEvent, '/parameter_events', self._on_event,
                                                QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))
        threading.Thread(target=self._read, name='gains', daemon=True).start()

    def _read(self):
        # blocking calls, on this thread of its own: the node spins on another
        while self.reported is None and self.node.context.ok():
            if not self.parameters.wait_until_up(5.0):
                continue
            try:
                self.reported = self.parameters.get(GAINS)
            except validation.InputError:
                continue
            self.changed.set()

    def _on_event(self, event):
        if event.node != self.server or self.reported is None:
            return
        changed = {p.name: parameter_value_to_python(p.value) for p in event.changed_parameters if p.name in GAINS}
        if changed:
            self.reported = dict(self.reported, **changed)
            self.changed.set()

    def set(self, request):
        """Blocking (a service call): run off the web server's loop."""
        name, value = validation.gain(request.get('name'), request.get('value'), self.ranges)
        problem = self.parameters.set(name, value)
        if problem:
            raise validation.InputError(problem)
        self.reported = dict(self.reported or {}, **self.parameters.get(GAINS))
        self.changed.set()
        return '%s set; the server reports %g' % (name, self.reported[name])
