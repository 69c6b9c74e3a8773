"""FuzzyServer's params: defaults from the definition, position mode by default, nonsense rejected."""
import math
import os

import pytest

from tutorial_controller.ros1.servo.fuzzy_node import load_settings, make_law
from tutorial_controller.params import ParamError, validate

SERVO_YAML = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'fuzzy', 'servo.yaml')


def reader(raw):
    """The validation read_private does, on a dict instead of the parameter server."""
    return lambda specs: validate(specs, raw)


def test_defaults_are_the_chapters():
    definition, settings = load_settings(reader({'definition': SERVO_YAML}))
    assert settings['command_mode'] == 'position' and settings['rate'] == 100.0
    assert settings['gain'] == pytest.approx(1 / 90.0)
    assert (settings['output_min'], settings['output_max']) == pytest.approx((-math.pi, math.pi))
    assert definition.out_of_range == 'zero' and settings['goal_tolerance'] == 0.0
    law = make_law(definition, settings)
    assert law.gain == settings['gain'] and law.controller.definition.digest == definition.digest


def test_params_override_the_definition():
    definition, settings = load_settings(reader({'definition': SERVO_YAML, 'out_of_range': 'clamp',
                                                 'gain': 0.02, 'output_max': 1.0}))
    assert definition.out_of_range == 'clamp'
    law = make_law(definition, settings)
    assert (law.gain, law.output_max) == (0.02, 1.0)


@pytest.mark.parametrize('raw, message', [
    ({'out_of_range': 'wrap'}, 'out_of_range'),
    ({'definition': '/nonexistent/servo.yaml'}, 'No such file'),
    ({'output_min': 1.0, 'output_max': -1.0}, 'output_min'),
    ({'gain': float('nan')}, 'finite'),
    ({'gain': -1 / 90.0}, 'gain'),          # positive feedback: the servo would run to a limit
    ({'gain': 0.0}, 'gain'),                # the servo would never move
    ({'command_mode': 'torque'}, 'command_mode'),
    ({'rate': 0.0}, 'rate'),
])
def test_nonsense_is_a_param_error(raw, message):
    raw = dict({'definition': SERVO_YAML}, **raw)
    with pytest.raises(ParamError, match=message):
        load_settings(reader(raw))


def test_a_broken_definition_file_is_a_param_error(tmp_path):
    path = tmp_path / 'broken.yaml'
    path.write_text(open(SERVO_YAML).read().replace('[N, N, NB]', '[N, N, XX]'))
    with pytest.raises(ParamError, match="no term 'XX'"):
        load_settings(reader({'definition': str(path)}))


def test_open_law_limits_default_to_the_servos_range(tmp_path):
    # a definition may leave the law's limits open (+-inf); a position command must still be bounded
    text = open(SERVO_YAML).read()
    assert 'limits:' in text
    path = tmp_path / 'open.yaml'
    path.write_text('\n'.join(line for line in text.splitlines() if 'limits:' not in line) + '\n')
    definition, settings = load_settings(reader({'definition': str(path)}))
    assert not math.isfinite(definition.law_limits[1])
    assert (settings['output_min'], settings['output_max']) == pytest.approx((-math.pi, math.pi))
