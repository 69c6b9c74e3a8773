"""The PID server's params and its live gain changes, pure (no middleware): both PID nodes (``ros1.servo.pid_node``
on rospy with dynamic_reconfigure, ``ros2.servo.server`` on rclpy with a parameter callback) read and change
the law through these.

``PID_PARAMS``: the law's specs (gains within [0, ``GAIN_MAX``], cfg/Pid.cfg's range); ``make_law(settings)``;
``check_output_limits(settings)``; ``retune(law, requested)`` takes new gains without a bump.
"""
import math

from tutorial_controller.params import Param, ParamError, non_negative, one_of, ordered_limits
from tutorial_controller.pid import ANTI_WINDUP_MODES, CHAPTER_GAINS, DERIVATIVE_SOURCES, PidLaw

GAIN_MAX = 100.0   # cfg/Pid.cfg's upper bound
GAINS = ('kp', 'ki', 'kd')


def gain(value):
    return None if 0.0 <= value <= GAIN_MAX else 'must be within [0, %g]' % GAIN_MAX


gain.bounds = (0.0, GAIN_MAX)

PID_PARAMS = [
    Param('kp', CHAPTER_GAINS['kp'], float, gain), Param('ki', CHAPTER_GAINS['ki'], float, gain),
    Param('kd', CHAPTER_GAINS['kd'], float, gain),
    Param('output_min', -math.pi), Param('output_max', math.pi),
    Param('anti_windup', 'clamp', str, one_of(*ANTI_WINDUP_MODES)),
    Param('tracking_gain', 1.0, float, non_negative),
    Param('derivative_on', 'error', str, one_of(*DERIVATIVE_SOURCES)),
    Param('derivative_filter', 0.0, float, non_negative),
    Param('gain_transfer_time', 0.5, float, non_negative),
]


def check_output_limits(settings):
    """The one check across params; returns the settings when they are fine."""
    ordered_limits(settings['output_min'], settings['output_max'])
    return settings


def make_law(settings):
    return PidLaw(kp=settings['kp'], ki=settings['ki'], kd=settings['kd'],
                  output_min=settings['output_min'], output_max=settings['output_max'],
                  anti_windup=settings['anti_windup'], derivative_on=settings['derivative_on'],
                  derivative_filter=settings['derivative_filter'], tracking_gain=settings['tracking_gain'],
                  gain_transfer_time=settings['gain_transfer_time'])


def retune(law, requested):
    """Takes ``requested`` (name -> value of any of kp, ki, kd; the others stay) into ``law`` without a bump
    (``PidLaw.set_gains``: the change fades in over ``gain_transfer_time``). Returns (whether the gains
    changed, None), or (False, the ParamError) when a ``PID_PARAMS`` spec refuses a value: nothing changes.
    The caller holds the server's lock."""
    specs = {spec.name: spec for spec in PID_PARAMS}
    try:
        gains = {name: specs[name].convert(requested.get(name, getattr(law, name))) for name in GAINS}
    except ParamError as error:
        return False, error
    if tuple(gains[name] for name in GAINS) == (law.kp, law.ki, law.kd):
        return False, None
    law.set_gains(gains['kp'], gains['ki'], gains['kd'])
    return True, None


def gains_text(law):
    return 'gains kp %.4g ki %.4g kd %.4g' % (law.kp, law.ki, law.kd)
