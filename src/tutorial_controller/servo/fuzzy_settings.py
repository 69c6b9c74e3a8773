"""The fuzzy servo server's params, pure (no middleware): the definition, the law's gain and limits (their
defaults from the definition's law section) and the servo's params, position commands by default. Both
fuzzy nodes (``ros1.servo.fuzzy_node`` on rospy, ``ros2.servo.server`` on rclpy) read them through
``load_settings(read, servo_params)``, ``read(specs)`` being the middleware's reader.
"""
import math

from tutorial_controller.fuzzy import (OUT_OF_RANGE_MODES, IncrementalFuzzyLaw, compile_definition, load_definition,
                                       package_definition_path)
from tutorial_controller.params import Param, ParamError, one_of, ordered_limits, positive
from tutorial_controller.servo.control import with_command_mode

DEFINITION_PARAMS = [
    Param('definition', '', str, None, 'fuzzy definition .yaml, .fll, .fis or .fcl; empty = config/fuzzy/servo.yaml'),
    Param('out_of_range', 'zero', str, one_of(*OUT_OF_RANGE_MODES)),
]


def law_params(definition):
    """The law's params, their defaults taken from the definition's law section (limits it leaves open
    default to the servo's +-pi: a position command must be finite)."""
    low, high = (limit if math.isfinite(limit) else math.copysign(math.pi, limit) for limit in definition.law_limits)
    return [Param('gain', definition.law_gain, float, positive, 'output increment per unit of fuzzy output'),
            Param('output_min', low), Param('output_max', high)]


def load_settings(read, servo_params):
    """(definition, settings) from ``read`` (the node's params): ``DEFINITION_PARAMS`` first, then the law's
    and ``servo_params`` with position commands by default; ParamError on anything unusable."""
    first = read(DEFINITION_PARAMS)
    path = first['definition'] or package_definition_path('servo')
    try:
        definition = load_definition(path).with_out_of_range(first['out_of_range'])
    except (OSError, ValueError) as error:
        raise ParamError('~definition %r: %s' % (path, error))
    settings = dict(first, definition=path)
    settings.update(read(law_params(definition) + with_command_mode(servo_params, 'position')))
    ordered_limits(settings['output_min'], settings['output_max'])
    return definition, settings


def make_law(definition, settings):
    return IncrementalFuzzyLaw(compile_definition(definition), gain=settings['gain'],
                               limits=(settings['output_min'], settings['output_max']))


def position_warning(settings):
    """The warning for a fuzzy server on velocity commands (the law outputs a target angle), or None."""
    if settings['command_mode'] != 'position':
        return 'the fuzzy law outputs a target angle; ~command_mode %s will not hold it' % settings['command_mode']
    return None


def ready_text(definition, settings):
    return 'fuzzy controller %r from %s (out_of_range %s, gain %.6g)' % (
        definition.name, settings['definition'], definition.out_of_range, settings['gain'])
