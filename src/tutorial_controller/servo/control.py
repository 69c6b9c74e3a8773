"""The servo's goal control, pure (no middleware): whether a goal can be run, one control step of a law,
the settle check, the command that leaves the actuator safe, and the servo's params (``SERVO_SETTINGS``,
which every servo server reads beside its middleware's server params). ``ros1.servo.server`` wires it to rospy,
``ros2.servo.server`` to rclpy.
"""
import collections
import math

from tutorial_controller.control.controller import Controller
from tutorial_controller.control.lifecycle import Outcome, Step
from tutorial_controller.control.readings import Readings, Sensor
from tutorial_controller.control.settle import SettleCheck
from tutorial_controller.params import Param, non_negative, one_of, ordered_pair, positive

COMMAND_MODES = ('velocity', 'position')


def goal_problem(setpoint, position_limits):
    """Why a goal's setpoint cannot be run, or None when it can."""
    if not math.isfinite(setpoint):
        return 'goal position %r is not a finite number' % setpoint
    low, high = position_limits
    if not low <= setpoint <= high:
        return 'goal position %.6g rad is outside ~position_limits [%.6g, %.6g]' % (setpoint, low, high)
    return None


def setpoint_problem(value):
    """Why a /cmd_pos value cannot become a goal, or None (the clients' check)."""
    return None if math.isfinite(value) else '/cmd_pos %r is not a finite angle' % value


def feedback_text(feedback):
    """The chapter client's feedback line."""
    return 'Got Feedback of Progress to Goal: position: %f' % feedback.position


def safe_command(command_mode, measurement):
    """The command that leaves the servo at rest: zero speed, or hold the measured angle."""
    if command_mode == 'velocity':
        return 0.0
    if command_mode == 'position':
        if measurement is None:
            return None   # no angle to hold: publish nothing rather than drive the servo to 0
        return measurement
    raise ValueError('command_mode must be one of %s' % ', '.join(COMMAND_MODES))


ENCODER_TOPIC = '/sensor/encoder/servo'
COMMAND_TOPIC, ERROR_TOPIC = '/motor/servo', '/control/error'

SERVO_SETTINGS = [
    Param('joint_name', 'servo_joint', str, lambda v: None if v else 'must not be empty'),
    Param('command_mode', 'velocity', str, one_of(*COMMAND_MODES)),
    Param('position_limits', [-math.pi, math.pi], list, ordered_pair),
    Param('sensor_timeout', 0.5, float, positive, 's of encoder silence that aborts a goal'),
    Param('goal_tolerance', 0.0, float, non_negative, 'rad; 0 = run until preempted'),
    Param('settle_time', 0.5, float, non_negative, 's within goal_tolerance to succeed'),
]


def with_command_mode(specs, default):
    """``specs`` with ``command_mode`` defaulting to ``default`` (the fuzzy law drives a position servo)."""
    return [Param('command_mode', default, str, one_of(*COMMAND_MODES)) if p.name == 'command_mode' else p
            for p in specs]


class ServoOutput(collections.namedtuple('ServoOutput', 'command error')):
    """A step's outputs: the command (rad/s or rad) and, for a control step, (setpoint, position, error),
    as ``/control/error`` carries them (None for the safe command)."""


class ServoControl(Controller):
    """The servo's goal controller: any law (``pid.PidLaw``, the fuzzy law) on a goal with a ``position``
    (the action's goal message, whatever the middleware); its feedback is ``{'position': ...}``.

    ``settings``: the validated ``SERVO_PARAMS`` of the node (``command_mode``, ``position_limits``,
    ``sensor_timeout``, ``goal_tolerance``, ``settle_time``, ``joint_name``). The law is any object with
    ``reset(measurement)`` and ``update(setpoint, measurement, dt) -> command`` (and optionally
    ``restart()``, called when a goal starts a new world); a law's owner changes it live under the
    server's lock."""

    def __init__(self, law, settings, clock):
        sensor = Sensor('position', 'reading of %s on %s' % (settings['joint_name'], ENCODER_TOPIC), 'encoder')
        Controller.__init__(self, Readings([sensor]), settings['sensor_timeout'], clock)
        self.law = law
        self._mode = settings['command_mode']
        self._limits = tuple(float(v) for v in settings['position_limits'])
        self._settle = SettleCheck(settings['goal_tolerance'], settings['settle_time'])
        self._settled_text = 'error within %.4f rad for %.3f s' % (settings['goal_tolerance'], settings['settle_time'])

    def validate(self, goal):
        return goal_problem(goal.position, self._limits)

    def starting(self, goal, measurement, restarted):
        restart = getattr(self.law, 'restart', None)
        if restarted and restart is not None:   # a new world: the law forgets the old one's state
            restart()
        self.law.reset(measurement[0])
        self._settle.reset()

    def update(self, goal, now, measurement, dt):
        setpoint, position = goal.position, measurement[0]
        command = self.law.update(setpoint, position, dt)
        if not math.isfinite(command):
            return Step(None, outcome=Outcome.ABORTED, reason='control law returned %r for setpoint %.6g, position %.6g'
                        % (command, setpoint, position))
        error = setpoint - position
        output = ServoOutput(command, (setpoint, position, error))
        feedback = {'position': position}
        if self._settle.settled(error, now):
            return Step(output, feedback, Outcome.SUCCEEDED, self._settled_text)
        return Step(output, feedback)

    def stopping(self):
        command = safe_command(self._mode, self.readings.latest('position'))
        return None if command is None else ServoOutput(command, None)
