"""Node ``foxglove_bridge`` on rospy: a Foxglove WebSocket server (foxglove-sdk) that Foxglove connects to
(``ws://localhost:8765``), the same channels, checks and parameters as ``ros2.foxglove_bridge``::

    roslaunch tutorial_controller tutorial.launch foxglove:=true
    rosrun tutorial_controller foxglove_bridge _controller:=air2 __ns:=air2

The channels are ``bridge.channels``' topics, each advertised as the bridge subscribes, with the ``ros1msg``
schema of its type known in advance (``channels.ros1_types``: the generated class's full definition), so
that a client sees a goal's topics before the first goal; its ROS 1 serialized messages are passed on as
they came (``rospy.AnyMsg``: nothing is decoded on the way), stamped with ROS time (the simulator's /clock
under ``use_sim_time``). A client may publish only
``/cmd_pos`` (servo) or ``cmd_vel`` (AIR-2), ``json`` or ``ros1``, and only values the server's own
limits take (its params, ``bridge.client_publish``); anything else gets an error status. The PID's
``kp``, ``ki``, ``kd`` are Foxglove parameters: judged by their specs, then set through the server's
dynamic_reconfigure, whose answer is given back. Bound wider than loopback it refuses to start unless
``~allow_remote`` (the protocol has no authentication).

:ROS Parameters:
"""
import roslib.message
import rospy
from geometry_msgs.msg import Twist
from std_msgs.msg import Float64

from tutorial_controller.air2.switcher import Switcher
from tutorial_controller.bridge import channels
from tutorial_controller.bridge.client_publish import ClientTopics
from tutorial_controller.bridge.server import FoxgloveServer
from tutorial_controller.bridge.settings import PARAMS, USUAL_SERVERS, check_bind
from tutorial_controller.dashboard.validation import InputError
from tutorial_controller.params import ParamError, documented
from tutorial_controller.ros1.dashboard.links import GAINS, GainsLink
from tutorial_controller.ros1.node import bad_parameter, read_private
from tutorial_controller.ros1.servo.server import SERVO_PARAMS
from tutorial_controller.ros1.tuning import Tuning, readers

if __doc__:   # absent under python -OO
    __doc__ += documented(PARAMS)

AIR2_LIMITS = (('linear_threshold', 0.002), ('angular_threshold', 0.005), ('max_linear_speed', 0.1),
               ('max_angular_speed', 0.2))   # ros1.air2.server's defaults where its launch sets nothing


class Gains(object):
    """The PID's gains through the server's dynamic_reconfigure (``GainsLink``) for ``FoxgloveServer``."""

    def __init__(self, server):
        self.link = GainsLink(server)
        self._answered = (None, {})   # (the report it answered, the gains of the server's answer)

    def current(self):
        """The gains the server reported, or those of its answer to the last change until it reports again
        (its report comes by a callback of its own, maybe after the answer)."""
        reported, answered = self._answered
        if reported is self.link.reported:
            return dict(self.link.reported or {}, **answered)
        return dict(self.link.reported or {})

    def set(self, name, value):
        if self.link.client is None:
            return 'the gains are not available yet (no dynamic_reconfigure server %s)' % self.link.server
        reported = self.link.reported
        answer = self.link.client.update_configuration({name: value})
        self._answered = (reported, {k: answer[k] for k in GAINS if k in answer})
        return None if answer.get(name) == value else '%s: the server runs %r, not %r' % (name, answer.get(name), value)


def fields(msg):
    if not hasattr(msg, '__slots__'):
        return msg
    return {name: fields(getattr(msg, name)) for name in msg.__slots__}


class Ros1FoxgloveBridge(object):
    def __init__(self, settings):
        self.controller = settings['controller']
        self._tuning = Tuning(True)   # raw reads only (``tuning.readers``); without them nothing is forwarded
        server = rospy.resolve_name(settings['server'] or USUAL_SERVERS[self.controller])
        if self.controller == 'air2':
            switcher = Switcher(*(float(rospy.get_param(server + '/' + n, d)) for n, d in AIR2_LIMITS))
            self.topics = ClientTopics('air2', 1, switcher=switcher)
            self._msg_class, self._command = Twist, rospy.Publisher('cmd_vel', Twist, queue_size=10)
        else:
            default = next(p.default for p in SERVO_PARAMS if p.name == 'position_limits')
            limits = tuple(float(v) for v in rospy.get_param(server + '/position_limits', default))
            self.topics = ClientTopics(self.controller, 1, limits=limits)
            self._msg_class, self._command = Float64, rospy.Publisher('/cmd_pos', Float64, queue_size=10)
        gains = Gains(server) if self.controller == 'pid' else None
        self.foxglove = FoxgloveServer('tutorial_controller %s (ROS 1)' % self.controller, settings['bind'],
                                       settings['port'], self.topics, self._publish, 'ros1',
                                       {'ros1': self._decode}, gains, rospy.logwarn)
        self.subscribers = [self._watch(topic, typename) for topic, typename in channels.ros1_types(self.controller)]

    def _watch(self, topic, typename):
        """The channel of ``topic`` (advertised now, from its type) and the subscriber that feeds it."""
        msg_class = roslib.message.get_message_class(typename)
        if msg_class is None:
            raise RuntimeError('%s: no ROS 1 message type %s on this machine' % (topic, typename))
        name = rospy.resolve_name(topic)
        self.foxglove.channel(name, msg_class._type, 'ros1msg', msg_class._full_text, 'ros1')
        return rospy.Subscriber(topic, rospy.AnyMsg, self._forward(name), queue_size=10)

    def _decode(self, data):
        try:
            return fields(self._msg_class().deserialize(bytes(data)))
        except Exception as error:
            raise InputError('not a ROS 1 %s: %s' % (self._msg_class._type, error))

    def _publish(self, values):
        if self.controller == 'air2':
            msg = Twist()
            msg.linear.x, msg.linear.y, msg.angular.z = values
        else:
            msg = Float64(data=values)
        self._command.publish(msg)

    def _forward(self, topic):
        server = self.foxglove

        def on_message(msg):
            data = readers.raw_bytes(self._tuning, msg)   # the bytes as received: nothing deserialized
            if data is not None:
                server.log(topic, data, rospy.get_rostime().to_nsec())
        return on_message


def main():
    rospy.init_node('foxglove_bridge')
    try:
        settings = read_private(PARAMS)
        check_bind(settings)
        bridge = Ros1FoxgloveBridge(settings)
    except (ParamError, ValueError, RuntimeError) as error:
        bad_parameter(error)
    rospy.loginfo('%s: Foxglove WebSocket server on ws://%s:%d (%s)', rospy.get_name(), settings['bind'],
                  bridge.foxglove.port, settings['controller'])
    rospy.set_param('~url', 'ws://%s:%d' % (settings['bind'], bridge.foxglove.port))
    rospy.spin()
    bridge.foxglove.stop()
