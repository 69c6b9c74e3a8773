"""The YAML definition: the servo file loads as the chapter's controller, nonsense is rejected clearly."""
import copy
import os

import pytest
import yaml

from tutorial_controller.fuzzy.formats.yaml_reader import definition_from_dict
from tutorial_controller.fuzzy import FuzzyDefinition, load_definition

SERVO_YAML = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'fuzzy', 'servo.yaml')
SERVO = load_definition(SERVO_YAML)
with open(SERVO_YAML) as _stream:
    RAW = yaml.safe_load(_stream)


def test_servo_file_is_the_chapters_controller():
    assert [v.name for v in SERVO.inputs] == ['e', 'ce']
    assert (SERVO.inputs[0].low, SERVO.inputs[0].high) == (-7.0, 7.0)
    assert SERVO.inputs[1].terms['N'].kind == 'Trapezoid' and SERVO.inputs[1].terms['N'].params == (-7.0, -7.0, -1.75, 0.0)
    assert SERVO.inputs[1].terms['Z'].kind == 'Triangle' and SERVO.inputs[1].terms['Z'].params == (-1.75, 0.0, 1.75)
    assert SERVO.output.term_names == ['NB', 'NS', 'Z', 'PS', 'PB']
    assert (SERVO.output.low, SERVO.output.high, SERVO.default) == (-3.5, 3.5, 0.0)
    assert len(SERVO.engine.blocks[0].rules) == 9 and SERVO.output.defuzzifier == ('Centroid', 200)
    assert SERVO.out_of_range == 'zero' and not SERVO.is_general
    assert SERVO.law_gain == pytest.approx(1 / 90.0)


def test_digest_follows_content_not_identity():
    same = definition_from_dict(copy.deepcopy(RAW))
    assert same.digest == SERVO.digest
    assert SERVO.with_out_of_range('clamp').digest != SERVO.digest
    assert SERVO.out_of_range == 'zero'   # with_out_of_range returns a new definition


def broken(change):
    raw = copy.deepcopy(RAW)
    raw.setdefault('law', {})
    change(raw)
    return raw


@pytest.mark.parametrize('change, message', [
    (lambda r: r.update(out_of_range='wrap'), 'out_of_range'),
    (lambda r: r.update(implication='product'), 'implication'),
    (lambda r: r.update(resolution=1), 'resolution'),
    (lambda r: r.update(colour='red'), 'unknown keys'),
    (lambda r: r['inputs'][0]['terms'].update(Z=['gaussian', 0, 1]), 'expected'),
    (lambda r: r['inputs'][0]['terms'].update(Z=['triangle', 1, 0, 2]), 'non-decreasing'),
    (lambda r: r['inputs'][0]['terms'].update(Z=['triangle', 0, 1]), 'takes 3 vertices'),
    (lambda r: r['inputs'][0]['terms'].update(P=['trapezoid', 0, 1.75, 7, 8]), 'leave the range'),
    (lambda r: r['inputs'][0].update(range=[7, -7]), 'low < high'),
    (lambda r: r['rules'].append(['N', 'N', 'PB']), 'contradicts rule 1'),
    (lambda r: r['rules'].append(['N', 'Q', 'PB']), "no term 'Q'"),
    (lambda r: r['rules'].append(['N', 'NB']), 'expected'),
    (lambda r: r['output'].update(default=float('nan')), 'finite'),
    (lambda r: r['law'].update(limits=[1, 1]), 'low < high'),
    (lambda r: r['inputs'][0].update(name='angle error'), 'identifier'),
    (lambda r: r['output']['terms'].update({'is': ['triangle', 0, 1, 2]}), 'identifier'),
])
def test_nonsense_is_rejected_with_a_reason(change, message):
    with pytest.raises(ValueError, match=message):
        definition_from_dict(broken(change))


def test_a_file_error_names_the_file(tmp_path):
    path = tmp_path / 'bad.yaml'
    path.write_text('inputs: []\n')
    with pytest.raises(ValueError, match='bad.yaml'):
        load_definition(str(path))
