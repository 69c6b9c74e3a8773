"""What both sides of the dashboard share with ROS: subscriptions held while a page is open, an
action's client with the goal log its topics feed, a controller's gains through dynamic_reconfigure.
Callbacks only hand their data to the pure models (``model``); the panels read those.
"""
import threading
import time

import actionlib
import dynamic_reconfigure.client
import rospy
from actionlib_msgs.msg import GoalStatus, GoalStatusArray

from tutorial_controller.dashboard import validation
from tutorial_controller.dashboard.model import GoalLog
from tutorial_controller.dashboard.panels import Goals
from tutorial_controller.dashboard.robot_page import Subscription
from tutorial_controller.ros1.tuning import actions


STATE_NAMES = {value: name for name, value in vars(GoalStatus).items() if name.isupper()}
STATUS_FRESH_S = 2.0        # wall s: the server is up while its status (5 Hz) was heard within this
GAINS = ('kp', 'ki', 'kd')


class HeldSubscriptions(object):
    """``side.Subscription``s subscribed on ``start`` and unregistered on ``stop``."""

    def __init__(self, specs):
        self._specs, self._subs = list(specs), []

    def start(self):
        if not self._subs:
            self._subs = [rospy.Subscriber(spec.topic, spec.msg_class, spec.callback, queue_size=spec.queue_size,
                                           tcp_nodelay=spec.tcp_nodelay)
                          for spec in self._specs]

    def stop(self):
        for sub in self._subs:
            sub.unregister()
        self._subs = []

    def subscriber(self, topic):
        """The subscriber of ``topic`` while held, else None."""
        return next((sub for sub, spec in zip(self._subs, self._specs) if spec.topic == topic), None)


class ActionLink(object):
    """An action's client (it only sends and cancels) and the goal log fed by the server's goal, status
    and result topics, whoever sent the goals."""

    def __init__(self, action, action_class, target_of, tuning):
        spec = action_class()
        self.name = rospy.resolve_name(action)
        self.client = actionlib.SimpleActionClient(action, action_class)
        # what the page shows comes from the server's topics below, so the client's own feedback
        # subscription (every control step's feedback) goes where the tuning allows
        actions.drop_feedback(tuning, self.client)
        self._status_heard = None   # wall time of the last status message
        self.goals = GoalLog()
        self.changed = threading.Event()
        self._target_of = target_of
        # goals and results come at human rates: always heard, so a page opened later knows the last goal
        self._always = [
            rospy.Subscriber(action + '/goal', type(spec.action_goal), self._on_goal, queue_size=20),
            rospy.Subscriber(action + '/result', type(spec.action_result), self._on_result, queue_size=20)]
        self.subscriptions = [Subscription(action + '/status', GoalStatusArray, self._on_status, 2)]

    def _on_goal(self, msg):
        self.goals.on_goal(msg.goal_id.id, msg.goal_id.stamp.to_sec(), self._target_of(msg.goal))
        self.changed.set()

    def _on_status(self, msg):
        self._status_heard = time.monotonic()
        if self.goals.on_status([(s.goal_id.id, STATE_NAMES.get(s.status, str(s.status)), s.text)
                                 for s in msg.status_list]):
            self.changed.set()

    def _on_result(self, msg):
        if self.goals.on_result(msg.status.goal_id.id, STATE_NAMES.get(msg.status.status, str(msg.status.status)),
                                msg.status.text):
            self.changed.set()

    def server_up(self):
        """Whether the server's status was heard lately."""
        heard = self._status_heard
        return heard is not None and time.monotonic() - heard < STATUS_FRESH_S

    def panel(self):
        return Goals(self.goals, self.changed, self.server_up)

    def send(self, goal):
        self.client.send_goal(goal)

    def cancel(self, _request=None):
        self.client.cancel_all_goals()
        return 'cancel sent'


class GainsLink(object):
    """A controller's kp/ki/kd through dynamic_reconfigure: the values the server reports back (its
    parameter_updates), and the ranges it describes. The client connects in the background."""

    def __init__(self, server):
        self.server = server
        self.client = None
        self.reported = None
        self.ranges = {}
        self.changed = threading.Event()
        threading.Thread(target=self._connect, name='dynamic_reconfigure', daemon=True).start()

    def _connect(self):
        while not rospy.is_shutdown():
            try:
                client = dynamic_reconfigure.client.Client(self.server, timeout=5.0, config_callback=self._on_config)
            except rospy.ROSException:
                continue   # the server is not up yet
            descriptions = None
            while descriptions is None and not rospy.is_shutdown():
                descriptions = client.get_parameter_descriptions(timeout=5.0)
            self.ranges = {d['name']: (float(d['min']), float(d['max'])) for d in descriptions or ()
                           if d['name'] in GAINS}
            self.client = client
            self.changed.set()
            return

    def _on_config(self, config):
        self.reported = {name: config[name] for name in GAINS if name in config}
        self.changed.set()

    def set(self, request):
        """Blocking (a service call): run off the web server's loop."""
        if self.client is None:
            raise validation.InputError('the gains are not available yet (no dynamic_reconfigure server %s)'
                                        % self.server)
        name, value = validation.gain(request.get('name'), request.get('value'), self.ranges)
        answer = self.client.update_configuration({name: value})
        return '%s set; the server reports %g' % (name, answer[name])
