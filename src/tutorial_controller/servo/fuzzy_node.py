"""Node FuzzyServer: the chapter's fuzzy servo controller, action ``fuzzy_control`` (FuzzyControl.action).

The generic ``ServoActionServer`` (the same goals, feedback, /control/error, tolerance/settle and
bad-input handling as the PID server) runs the ``IncrementalFuzzyLaw`` on a controller compiled from a
definition file (config/fuzzy/servo.yaml by default; QtFuzzyLite's ``.fll``, MATLAB's ``.fis`` and IEC
61131-7 ``.fcl`` work too). The law's output is the servo's target angle, so
``~command_mode`` defaults to position here (on velocity commands it does not converge cleanly).

:ROS Parameters:
    ``~definition`` (str, ''): path of the fuzzy definition, by its extension: YAML (.yaml/.yml), fuzzylite
    FLL (.fll, as QtFuzzyLite saves it), MATLAB FIS (.fis) or IEC 61131-7 FCL (.fcl); '' = the package's config/fuzzy/servo.yaml. A file the engine cannot run is
    refused at start with one message naming the feature and its line (the node exits, status 2).
    ``~out_of_range`` (str, 'zero'): 'zero' (an input outside its range fires nothing: fuzzylite, the
    original) or 'clamp' (the input is clamped to the range: scikit-fuzzy).
    ``~gain`` (float, the definition's law.gain: 1/90): ``u += out * gain``.
    ``~output_min`` / ``~output_max`` (float, the definition's law.limits: -pi / pi): clamp of ``u``.
    Plus every ``servo.server.SERVO_PARAMS`` entry (``~rate``, ``~liveness_timeout``, ``~realtime_priority``, ``~transport_tuning``, ``~joint_name``, ``~command_mode``
    (default 'position' here), ``~position_limits``, ``~sensor_timeout``, ``~goal_tolerance``, ``~settle_time``).

Topics: see ``servo.server`` (/sensor/encoder/servo in; /motor/servo, /control/error out).
"""
import math

import rospy

from tutorial_controller.fuzzy import (OUT_OF_RANGE_MODES, IncrementalFuzzyLaw, compile_definition, load_definition,
                                       package_definition_path)
from tutorial_controller.params import Param, ParamError, one_of, ordered_limits, positive
from tutorial_controller.ros.node import read_private, run_node
from tutorial_controller.servo.control import COMMAND_MODES
from tutorial_controller.servo.server import SERVO_PARAMS, ServoActionServer

DEFINITION_PARAMS = [
    Param('definition', '', str, None, 'fuzzy definition .yaml, .fll, .fis or .fcl; empty = config/fuzzy/servo.yaml'),
    Param('out_of_range', 'zero', str, one_of(*OUT_OF_RANGE_MODES)),
]
# The fuzzy law drives a position servo: same servo params as the PID server, position commands by default.
FUZZY_SERVO_PARAMS = [Param('command_mode', 'position', str, one_of(*COMMAND_MODES)) if p.name == 'command_mode'
                      else p for p in SERVO_PARAMS]


def law_params(definition):
    """The law's params, their defaults taken from the definition's law section (limits it leaves open
    default to the servo's +-pi: a position command must be finite)."""
    low, high = (limit if math.isfinite(limit) else math.copysign(math.pi, limit) for limit in definition.law_limits)
    return [Param('gain', definition.law_gain, float, positive, 'output increment per unit of fuzzy output'),
            Param('output_min', low), Param('output_max', high)]


def load_settings(read=read_private):
    """(definition, settings) from the node's private params; ParamError on anything unusable."""
    first = read(DEFINITION_PARAMS)
    path = first['definition'] or package_definition_path('servo')
    try:
        definition = load_definition(path).with_out_of_range(first['out_of_range'])
    except (OSError, ValueError) as error:
        raise ParamError('~definition %r: %s' % (path, error))
    settings = dict(first, definition=path)
    settings.update(read(law_params(definition) + FUZZY_SERVO_PARAMS))
    ordered_limits(settings['output_min'], settings['output_max'])
    return definition, settings


def make_law(definition, settings):
    return IncrementalFuzzyLaw(compile_definition(definition), gain=settings['gain'],
                               limits=(settings['output_min'], settings['output_max']))


def make_server():
    from tutorial_controller.msg import FuzzyControlAction
    definition, settings = load_settings()
    law = make_law(definition, settings)
    if settings['command_mode'] != 'position':
        rospy.logwarn('%s: the fuzzy law outputs a target angle; ~command_mode %s will not hold it',
                      rospy.get_name(), settings['command_mode'])
    server = ServoActionServer('fuzzy_control', FuzzyControlAction, law, settings)
    server.start()
    rospy.loginfo('%s: fuzzy controller %r from %s (out_of_range %s, gain %.6g)', rospy.get_name(),
                  definition.name, settings['definition'], definition.out_of_range, settings['gain'])
    return server


def main():
    run_node('FuzzyServer', make_server)
