"""Node ``foxglove_bridge`` on rclpy: a Foxglove WebSocket server (foxglove-sdk) that Foxglove connects to
(``ws://localhost:8765``), for the wheels that have no foxglove_bridge::

    python -m tutorial_controller.ros2.foxglove_bridge --ros-args -p controller:=pid -p use_sim_time:=true

``ros2.launch`` starts it with ``foxglove:=true``. The channels are the topics of ``bridge.channels``
(servo: ``/control/error``, the encoder, the action's status and feedback; AIR-2: odometry, ground truth,
IMU, joint states, the tank marker, its action's status and feedback), each advertised once a publisher of
it shows in the graph, with its ``ros2msg`` schema (``record.definitions``) and its CDR messages passed on
as they came (raw subscriptions: nothing is decoded on the way). A client may publish only ``/cmd_pos``
(servo) or ``cmd_vel`` (AIR-2), ``json`` or ``cdr``, and only values the server's own limits take (read
from its parameters at the first message; ``bridge.client_publish``); anything else gets an error status
and is not published. The PID's ``kp``, ``ki``, ``kd`` are Foxglove parameters: a value is judged by its
spec, then set on the server (its parameters, as ``ros2 param set`` does) and the server's answer given.

Bound wider than loopback it refuses to start unless ``~allow_remote`` (the protocol has no
authentication; ``bridge.settings``).

:ROS Parameters:
    ``use_sim_time`` (bool, false): ROS 2's own switch; true stamps the messages with /clock's time.
"""
import sys
import threading

from geometry_msgs.msg import Twist
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from std_msgs.msg import Float64

from tutorial_controller.air2.switcher import Switcher
from tutorial_controller.bridge import channels
from tutorial_controller.bridge.client_publish import ClientTopics
from tutorial_controller.bridge.server import FoxgloveServer
from tutorial_controller.bridge.settings import PARAMS, USUAL_SERVERS, check_bind
from tutorial_controller.dashboard.validation import InputError
from tutorial_controller.params import ParamError, documented
from tutorial_controller.record.definitions import message_definition, typestore
from tutorial_controller.ros2 import qos
from tutorial_controller.ros2.message_types import fields, message_class
from tutorial_controller.ros2.node import bad_parameter, exit_now, finish, spin_in_background, start, wait_until_stopped
from tutorial_controller.ros2.params import declare
from tutorial_controller.ros2.server_parameters import ServerParameters
from tutorial_controller.servo.pid_params import GAINS

if __doc__:   # absent under python -OO
    __doc__ += documented(PARAMS)

LOOK_PERIOD_S = 0.5       # wall s between two looks at the graph for topics not advertised yet
SERVO_LIMITS = ('position_limits',)
AIR2_LIMITS = ('linear_threshold', 'angular_threshold', 'max_linear_speed', 'max_angular_speed')


class Gains(object):
    """The PID's gains for ``FoxgloveServer``: read from the server when first asked, then its answers."""

    def __init__(self, parameters):
        self.parameters, self._values = parameters, None

    def current(self):
        if self._values is None:
            try:
                self._values = self.parameters.get(GAINS)
            except InputError:
                return {}
        return dict(self._values)

    def set(self, name, value):
        problem = self.parameters.set(name, value)
        if problem is None:
            self._values = self.parameters.get(GAINS)
        return problem


class Ros2FoxgloveBridge(object):
    def __init__(self, node, settings):
        self.node, self.controller = node, settings['controller']
        server = settings['server'] or USUAL_SERVERS[self.controller]
        self.server_parameters = ServerParameters(node, server)
        self._topics = None
        if self.controller == 'air2':
            self._command = node.create_publisher(Twist, 'cmd_vel', qos.commands())
        else:
            self._command = node.create_publisher(Float64, '/cmd_pos', qos.commands())
        gains = Gains(self.server_parameters) if self.controller == 'pid' else None
        self.foxglove = FoxgloveServer('tutorial_controller %s (ROS 2)' % self.controller, settings['bind'],
                                       settings['port'], self, self._publish, 'cdr', {'cdr': self._decode_cdr},
                                       gains, node.get_logger().warning)
        self.store = typestore()
        self.waiting = [node.resolve_topic_name(t) for t in channels.watched(self.controller, 2)]
        self.subscriptions = {}
        self._clock = node.get_clock()
        self._timer = node.create_timer(LOOK_PERIOD_S, self.look)

    # ``FoxgloveServer``'s topics: a ``ClientTopics`` made once the server's limits are read
    def client_topics(self):
        if self._topics is None:
            if self.controller == 'air2':
                limits = self.server_parameters.get(AIR2_LIMITS)
                self._topics = ClientTopics('air2', 2, switcher=Switcher(*(limits[n] for n in AIR2_LIMITS)))
            else:
                limits = self.server_parameters.get(SERVO_LIMITS)['position_limits']
                self._topics = ClientTopics(self.controller, 2, limits=tuple(float(v) for v in limits))
        return self._topics

    def advertise_problem(self, topic, schema_name):
        return ClientTopics(self.controller, 2).advertise_problem(topic, schema_name)

    def checked(self, message):
        return self.client_topics().checked(message)

    def _decode_cdr(self, data):
        msg_class = Twist if self.controller == 'air2' else Float64
        try:
            return fields(deserialize_message(bytes(data), msg_class))
        except Exception as error:
            raise InputError('not a CDR %s: %s' % (msg_class.__name__, error))

    def _publish(self, values):
        if self.controller == 'air2':
            msg = Twist()
            msg.linear.x, msg.linear.y, msg.angular.z = values
        else:
            msg = Float64(data=values)
        self._command.publish(msg)

    def look(self):
        for topic in list(self.waiting):
            infos = self.node.get_publishers_info_by_topic(topic)
            if not infos:
                continue
            self.waiting.remove(topic)
            typename = infos[0].topic_type
            try:
                msg_class = message_class(typename)
                definition = message_definition(typename, self.store)
            except (ImportError, AttributeError, ValueError) as error:
                self.node.get_logger().error('%s (%s) not bridged: %s' % (topic, typename, error))
                continue
            latched = any(info.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for info in infos)
            profile = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                                 durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)
            self.foxglove.channel(topic, typename, 'ros2msg', definition, 'cdr')
            self.subscriptions[topic] = self.node.create_subscription(msg_class, topic, self._forward(topic), profile,
                                                                      raw=True)

    def _forward(self, topic):
        log, now = self.foxglove.log, self._clock.now

        def on_message(data):
            log(topic, data, now().nanoseconds)
        return on_message


def main(argv=None):
    node = start('foxglove_bridge', argv)
    try:
        settings = declare(node, PARAMS)
        check_bind(settings)
        bridge = Ros2FoxgloveBridge(node, settings)
    except (ParamError, ValueError, RuntimeError) as error:   # a port taken is a RuntimeError of the SDK
        bad_parameter(node, error)
    node.get_logger().info('Foxglove WebSocket server on ws://%s:%d (%s)' % (
        settings['bind'], bridge.foxglove.port, settings['controller']))
    spin_in_background(node)
    try:
        wait_until_stopped(node)
    finally:
        bridge.foxglove.stop()
        finish(node)
    exit_now()


if __name__ == '__main__':
    main(sys.argv)
