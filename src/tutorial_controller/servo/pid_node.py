"""Node TutorialServer: the chapter's PID ControllerServer, action ``pid_control`` (Tutorial.action).

The generic ``ServoActionServer`` runs the ``PidLaw``; this module reads and validates the PID's params
and lets dynamic_reconfigure (cfg/Pid.cfg) change kp, ki and kd at run time without a bump.

:ROS Parameters:
    ``~kp`` (1.5), ``~ki`` (0.1), ``~kd`` (0.0): gains, each in [0, 100] (the reconfigure range).
    ``~output_min`` (-pi), ``~output_max`` (pi): command limits; the chapter clamps the integral to them too.
    ``~anti_windup`` ('clamp'): 'clamp' (chapter) | 'back_calculation' | 'conditional'.
    ``~tracking_gain`` (1.0): 1/s, back_calculation only.
    ``~derivative_on`` ('error'): 'error' (chapter) | 'measurement' (no derivative kick).
    ``~derivative_filter`` (0.0): s, derivative low-pass time constant; 0 = off.
    ``~gain_transfer_time`` (0.5): s, time constant over which a live gain change fades in; 0 = at once.
    Plus every ``servo.server.SERVO_PARAMS`` entry (``~rate``, ``~liveness_timeout``, ``~realtime_priority``, ``~transport_tuning``, ``~joint_name``, ``~command_mode``,
    ``~position_limits``, ``~sensor_timeout``, ``~goal_tolerance``, ``~settle_time``).

Topics: see ``servo.server``. Dynamic reconfigure: ``/TutorialServer/set_parameters`` (kp, ki, kd).
"""
import math

import rospy

from tutorial_controller.params import Param, ParamError, non_negative, one_of, ordered_limits
from tutorial_controller.pid import ANTI_WINDUP_MODES, CHAPTER_GAINS, DERIVATIVE_SOURCES, PidLaw
from tutorial_controller.ros.node import read_private, run_node
from tutorial_controller.servo.server import SERVO_PARAMS, ServoActionServer

GAIN_MAX = 100.0   # cfg/Pid.cfg's upper bound


def gain(value):
    return None if 0.0 <= value <= GAIN_MAX else 'must be within [0, %g]' % GAIN_MAX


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


NODE_PARAMS = PID_PARAMS + SERVO_PARAMS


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


class PidServer(object):
    def __init__(self, settings):
        from dynamic_reconfigure.server import Server
        from tutorial_controller.cfg import PidConfig
        from tutorial_controller.msg import TutorialAction
        self.servo = ServoActionServer('pid_control', TutorialAction, make_law(settings), settings)
        self.servo.start()
        self._reconfigure = Server(PidConfig, self._on_reconfigure)

    def _on_reconfigure(self, config, level):
        """Takes new gains without a bump; a value the ~kp/~ki/~kd specs refuse (dynamic_reconfigure clamps
        to the bounds but lets NaN through) is refused with one error line, and the gains in force are
        reported back."""
        requested = {'kp': config.kp, 'ki': config.ki, 'kd': config.kd}
        specs = {spec.name: spec for spec in PID_PARAMS}
        with self.servo.lock:
            law = self.servo.law
            try:
                gains = {name: specs[name].convert(value) for name, value in requested.items()}
            except ParamError as error:
                rospy.logerr('%s: gains not changed: %s', rospy.get_name(), error)
                config.kp, config.ki, config.kd = law.kp, law.ki, law.kd
                return config
            if (gains['kp'], gains['ki'], gains['kd']) != (law.kp, law.ki, law.kd):
                law.set_gains(gains['kp'], gains['ki'], gains['kd'])
                rospy.loginfo('%s: gains kp %.4g ki %.4g kd %.4g', rospy.get_name(), law.kp, law.ki, law.kd)
        return config

def main():
    run_node('TutorialServer', lambda: PidServer(check_output_limits(read_private(NODE_PARAMS))))
