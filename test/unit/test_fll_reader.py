"""The FLL reader: round trips of every shipped YAML, the shipped servo.fll, the extension dispatch, and
one clear refusal (feature and file line) for whatever is not supported."""
import glob
import os

import numpy as np
import pytest

from tutorial_controller.fuzzy import compile_definition, load_definition, to_fll
from tutorial_controller.fuzzy import read_fll

CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'fuzzy')
SHIPPED = sorted(glob.glob(os.path.join(CONFIG, '*.yaml')))
EXAMPLES = '/usr/share/doc/fuzzylite/examples'


@pytest.mark.parametrize('mode', ['zero', 'clamp'])
@pytest.mark.parametrize('path', SHIPPED, ids=os.path.basename)
def test_export_then_import_gives_the_identical_definition(path, mode):
    definition = load_definition(path).with_out_of_range(mode)
    again = read_fll(to_fll(definition))
    assert not again.is_general
    assert to_fll(again) == to_fll(definition) and again.digest == definition.digest
    assert compile_definition(again) is compile_definition(definition)   # the same compiled fast path


def test_at_least_three_shipped_definitions():
    assert len(SHIPPED) >= 3


def test_the_shipped_servo_fll_is_the_export_of_servo_yaml(tmp_path):
    servo = load_definition(os.path.join(CONFIG, 'servo.yaml'))
    shipped = os.path.join(CONFIG, 'servo.fll')
    with open(shipped) as stream:
        assert stream.read() == to_fll(servo), 'regenerate: rosrun tutorial_controller export_fll -o config/fuzzy/servo.fll'
    loaded = load_definition(shipped)
    assert loaded.digest == servo.digest and loaded.law_gain == pytest.approx(1 / 90.0)


def test_without_the_law_description_the_yaml_defaults_apply():
    text = '\n'.join(line for line in to_fll(load_definition(os.path.join(CONFIG, 'servo.yaml'))).splitlines()
                     if not line.startswith('description:'))
    definition = read_fll(text)
    assert not definition.is_general and definition.law_gain == 1.0 and definition.law_limits[0] == -np.inf


@pytest.mark.parametrize('name', ['hybrid/tipper.fll', 'mamdani/AllTerms.fll', 'takagi-sugeno/approximation.fll',
                                  'mamdani/Laundry.fll'])
def test_a_general_definition_round_trips_through_to_fll(name):
    definition = load_definition(os.path.join(EXAMPLES, name))
    assert definition.is_general
    again = read_fll(to_fll(definition))
    assert again.digest == definition.digest


def test_a_general_definition_is_beyond_scikit_fuzzy():
    from tutorial_controller.lab.skfuzzy_model import build_skfuzzy
    with pytest.raises(ValueError, match='scikit-fuzzy cannot express'):
        build_skfuzzy(load_definition(os.path.join(EXAMPLES, 'hybrid/tipper.fll')))


def test_with_out_of_range_sets_every_inputs_lock_range_of_a_general_definition():
    definition = load_definition(os.path.join(EXAMPLES, 'hybrid/tipper.fll'))
    assert definition.out_of_range == 'clamp'
    zero = definition.with_out_of_range('zero')
    assert zero.out_of_range == 'zero' and all(not v.lock_range for v in zero.inputs)


def test_unknown_extension_is_refused(tmp_path):
    path = tmp_path / 'servo.json'
    path.write_text('{}')
    with pytest.raises(ValueError, match="unknown definition format '.json'"):
        load_definition(str(path))


GOOD = '''Engine: t
InputVariable: a
  enabled: true
  range: 0.000 1.000
  term: low Triangle 0.000 0.000 1.000
  term: high Triangle 0.000 1.000 1.000
OutputVariable: y
  enabled: true
  range: 0.000 1.000
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: 0.0
  term: low Triangle 0.000 0.000 1.000
  term: high Triangle 0.000 1.000 1.000
RuleBlock: r
  enabled: true
  conjunction: none
  disjunction: none
  implication: Minimum
  activation: General
  rule: if a is low then y is low
  rule: if a is high then y is high
'''


def _with(old, new):
    assert old in GOOD
    return GOOD.replace(old, new)


@pytest.mark.parametrize('text, line, words', [
    (_with('Triangle 0.000 1.000 1.000\nOutputVariable', 'Smooth 0.5 0.5\nOutputVariable'), 6, "term class 'Smooth'"),
    (_with('activation: General', 'activation: Sometimes'), 20, "activation 'Sometimes' is not one of fuzzylite's"),
    (_with('activation: General', 'activation: Highest'), 20, 'expected a number'),
    (_with('activation: General', 'activation: Threshold => 0.5'), 20, 'takes "comparison value"'),
    (_with('defuzzifier: Centroid 100', 'defuzzifier: LargestOfArea 100'), 11, "defuzzifier 'LargestOfArea'"),
    (_with('aggregation: Maximum', 'aggregation: Average'), 10, "aggregation 'Average'"),
    (_with('if a is high then y is high', 'if a is high and a is low then y is high'), 22, 'conjunction: none'),
    (_with('if a is high then y is high', 'if a is tall then y is high'), 22, "a has no term 'tall'"),
    (_with('if a is high then y is high', 'if a is high then y is very'), 22, 'expected a term'),
    (_with('if a is high then y is high', 'when a is high then y is high'), 22, 'expected "if'),
    (_with('implication: Minimum', 'implication: none'), 21, 'needs an implication operator'),
    (_with('  enabled: true\n  range: 0.000 1.000\n  term: low', '  enabled: true\n  range: 0.000 1.000\n  colour: red\n  term: low'),
     5, "unknown key 'colour'"),
    (_with('term: low Triangle 0.000 0.000 1.000\n  term: high Triangle 0.000 1.000 1.000\nRule',
           'term: low Triangle 0.000 0.000 1.000\n  term: high Function __import__(1)\nRule'), 14, "unknown variable '__import__'"),
    (_with('Engine: t', 'Engines: t'), 1, 'must start with "Engine'),
])
def test_unsupported_or_wrong_is_refused_with_the_feature_and_the_line(tmp_path, text, line, words):
    path = tmp_path / 'bad.fll'
    path.write_text(text)
    with pytest.raises(ValueError) as error:
        load_definition(str(path))
    message = str(error.value)
    assert message.startswith('%s:%d: ' % (path, line)), message
    assert words in message, message
    assert message.count('\n') == 0


def test_fuzzylite_5_names_are_read_as_fuzzylite_6_reads_them():
    text = _with('aggregation: Maximum', 'accumulation: Maximum').replace('implication: Minimum\n  activation: General',
                                                                         'activation: Minimum')
    definition = read_fll(text.replace('default: 0.0', 'default: 0.0\n  lock-valid: true'), source='old.fll')
    output, block = definition.outputs[0], definition.engine.blocks[0]
    assert output.aggregation == 'Maximum' and output.lock_previous and block.implication == 'Minimum'
    assert [note.split(': ', 1)[0] for note in definition.notes] == ['old.fll:10', 'old.fll:13', 'old.fll:20']


def test_the_good_base_file_loads():
    assert not read_fll(GOOD).is_general   # one input: the fast path
