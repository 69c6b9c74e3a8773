"""The servers take .fll definitions: FuzzyServer's ~definition and AIR-2's wheel/steering definitions
(load_definition dispatches on the extension); a bad file is refused at start with its line."""
import os

import pytest

from tutorial_controller.air2.motion_control import load_compiled
from tutorial_controller.fuzzy import load_definition, to_fll
from tutorial_controller.ros1.servo.fuzzy_node import load_settings, make_law
from tutorial_controller.params import ParamError, validate

CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'fuzzy')


def reader(raw):
    return lambda specs: validate(specs, raw)


def test_fuzzy_server_from_the_shipped_fll_is_the_yaml_server():
    from_yaml, yaml_settings = load_settings(reader({'definition': os.path.join(CONFIG, 'servo.yaml')}))
    from_fll, fll_settings = load_settings(reader({'definition': os.path.join(CONFIG, 'servo.fll')}))
    assert from_fll.digest == from_yaml.digest
    assert {k: v for k, v in fll_settings.items() if k != 'definition'} == \
        {k: v for k, v in yaml_settings.items() if k != 'definition'}
    assert make_law(from_fll, fll_settings).controller is make_law(from_yaml, yaml_settings).controller


def test_fuzzy_server_refuses_a_bad_fll_with_its_line(tmp_path):
    text = to_fll(load_definition(os.path.join(CONFIG, 'servo.yaml'))).replace('activation: General',
                                                                               'activation: Sometimes')
    path = tmp_path / 'tuned.fll'
    path.write_text(text)
    line = text.splitlines().index('  activation: Sometimes') + 1
    with pytest.raises(ParamError, match=r"~definition .*tuned.fll:%d: activation 'Sometimes' is not one of fuzzylite's"
                       % line):
        load_settings(reader({'definition': str(path)}))


def test_fuzzy_server_refuses_a_controller_the_servo_law_cannot_drive():
    tipper = '/usr/share/doc/fuzzylite/examples/hybrid/tipper.fll'
    definition, settings = load_settings(reader({'definition': tipper}))
    with pytest.raises(ValueError, match='one output'):
        make_law(definition, settings)


@pytest.mark.parametrize('name', ['air2_wheel_speed', 'air2_steering'])
def test_air2_definitions_load_from_fll(tmp_path, name):
    yaml = os.path.join(CONFIG, name + '.yaml')
    fll = tmp_path / (name + '.fll')
    fll.write_text(to_fll(load_definition(yaml)))
    assert load_compiled(str(fll)) is load_compiled(yaml)   # the same compiled fast path: the tick is unchanged
