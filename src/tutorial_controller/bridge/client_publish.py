"""What a Foxglove client may publish (pure): ``/cmd_pos`` to a servo's client, AIR-2's ``cmd_vel`` to
its, and only values the servers take: the servo's set-point within its ``~position_limits``
(``validation.setpoint``), AIR-2's body velocity within its speed limits (``validation.cmd_vel``). Every
other topic, and any value the server would refuse, is refused with ``validation.InputError`` saying why.

A client's message comes as JSON (Foxglove's ``json`` encoding) or in the middleware's own encoding (CDR,
ROS 1), which the middleware's side decodes into the same plain fields (``fields``) first.
"""
import json

from tutorial_controller.dashboard import validation

FLOAT64 = {1: 'std_msgs/Float64', 2: 'std_msgs/msg/Float64'}
TWIST = {1: 'geometry_msgs/Twist', 2: 'geometry_msgs/msg/Twist'}


class ClientTopics(object):
    """The one topic a client of ``controller`` may publish and the check of its values. ``limits``: the
    servo server's (low, high) position limits; ``switcher``: AIR-2's ``Switcher`` (its speed limits)."""

    def __init__(self, controller, ros_version, limits=None, switcher=None):
        self.controller = controller
        if controller == 'air2':
            self.topic, self.schema_name, self._switcher = 'cmd_vel', TWIST[ros_version], switcher
        else:
            self.topic, self.schema_name, self._limits = '/cmd_pos', FLOAT64[ros_version], limits

    def advertise_problem(self, topic, schema_name):
        """Why a client may not publish on ``topic`` (None: it may)."""
        if topic.lstrip('/') != self.topic.lstrip('/'):
            return 'a client may publish only on %s (not %s)' % (self.topic, topic)
        if schema_name and schema_name.replace('/msg/', '/') != self.schema_name.replace('/msg/', '/'):
            return '%s takes %s, not %s' % (self.topic, self.schema_name, schema_name)
        return None

    def checked(self, message):
        """The values to publish from a decoded message (a dict of its fields): the set-point, or
        (x_dot, y_dot, theta_dot); InputError when the server would refuse them."""
        if not isinstance(message, dict):
            raise validation.InputError('%s: expected a message object, got %r' % (self.topic, message))
        if self.controller != 'air2':
            return validation.setpoint(message.get('data'), self._limits)
        linear, angular = message.get('linear') or {}, message.get('angular') or {}
        for name, value in (('linear.z', linear.get('z', 0.0)), ('angular.x', angular.get('x', 0.0)),
                            ('angular.y', angular.get('y', 0.0))):
            if validation.number(value, name) != 0.0:
                raise validation.InputError('%s: %s must be 0 (AIR-2 moves on the tank\'s surface)' % (self.topic, name))
        return validation.cmd_vel(linear.get('x', 0.0), linear.get('y', 0.0), angular.get('z', 0.0), self._switcher)


def json_fields(data):
    """A ``json``-encoded client message as its fields; InputError for text that is not JSON."""
    try:
        return json.loads(bytes(data).decode('utf-8'))
    except (UnicodeDecodeError, ValueError) as error:
        raise validation.InputError('not a JSON message: %s' % error)
