"""MATLAB FIS and IEC 61131-7 FCL: the readers refuse what they cannot take with the file line and the
feature, a FIS row fuzzylite cannot load is skipped and named, and the FIS writer's text evaluates in the
fuzzylite program (its own FIS import) as in the package. The Debian examples of both formats are
checked in test_fll_fuzzylite_examples."""
import glob
import os

import pytest

from fll_points import points, same
from tutorial_controller.fuzzy import compile_definition, load_definition, to_fll
from tutorial_controller.fuzzy.formats.fis_reader import read_fis
from tutorial_controller.fuzzy.formats.fis_writer import fis_losses, to_fis
from tutorial_controller.lab.fuzzylite_cli import run_fuzzylite_file

EXAMPLES = '/usr/share/doc/fuzzylite/examples'
CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'fuzzy')
FIS = """[System]
Name='t'
Type='mamdani'
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='a'
Range=[0 1]
MF1='low':'trimf',[0 0 1]
MF2='high':'trimf',[0 1 1]

[Output1]
Name='y'
Range=[0 1]
MF1='low':'trimf',[0 0 1]
MF2='high':'trimf',[0 1 1]

[Rules]
1, 1 (1) : 1
2, 2 (0.5) : 1
"""
FCL = """FUNCTION_BLOCK t
VAR_INPUT
  a : REAL;
END_VAR
VAR_OUTPUT
  y : REAL;
END_VAR
FUZZIFY a
  RANGE := (0 .. 1);
  TERM low := Triangle 0 0 1;
  TERM high := Triangle 0 1 1;
END_FUZZIFY
DEFUZZIFY y
  RANGE := (0 .. 1);
  TERM low := Triangle 0 0 1;
  TERM high := Triangle 0 1 1;
  METHOD : COG;
  ACCU : MAX;
  DEFAULT := nan;
END_DEFUZZIFY
RULEBLOCK rules
  AND : MIN;
  ACT : MIN;
  RULE 1 : if a is low then y is low;
  RULE 2 : if a is high then y is high;
END_RULEBLOCK
END_FUNCTION_BLOCK
"""


def _with(text, old, new):
    assert old in text
    return text.replace(old, new)


def test_the_base_files_load_and_agree():
    fis, fcl = load_text(FIS, 'fis'), load_text(FCL, 'fcl')
    assert fis.is_general and not fcl.is_general   # a weight takes the FIS file off the fast path
    assert [r.text for r in fis.engine.blocks[0].rules] == ['if a is low then y is low',
                                                            'if a is high then y is high with 0.500']
    assert compile_definition(fcl).evaluate(0.25) == pytest.approx(compile_definition(load_text(
        _with(FIS, '2, 2 (0.5) : 1', '2, 2 (1) : 1'), 'fis')).evaluate(0.25), abs=1e-15)


def load_text(text, extension, folder=None):
    import tempfile
    folder = folder or tempfile.mkdtemp(prefix='fisfcl_')
    path = os.path.join(str(folder), 'file.' + extension)
    with open(path, 'w') as stream:
        stream.write(text)
    return load_definition(path)


@pytest.mark.parametrize('text, extension, line, words', [
    (_with(FIS, "'trimf',[0 1 1]\n\n[Output1]", "'stepmf',[0 1]\n\n[Output1]"), 'fis', 14, "'stepmf' is not supported"),
    (_with(FIS, "DefuzzMethod='centroid'", "DefuzzMethod='median'"), 'fis', 8, "DefuzzMethod 'median'"),
    (_with(FIS, "Type='mamdani'", "Colour='red'"), 'fis', 3, "key 'Colour' is not supported"),
    (_with(FIS, '1, 1 (1) : 1', '1.7, 1 (1) : 1'), 'fis', 23, 'no hedge is defined in FIS'),
    (_with(FIS, '1, 1 (1) : 1', '1, 1 (1) : 3'), 'fis', 23, "connective '3'"),
    (_with(FIS, '1, 1 (1) : 1', '3, 1 (1) : 1'), 'fis', 23, 'refers to a term'),
    (_with(FIS, '1, 1 (1) : 1', '1 1, 1 (1) : 1'), 'fis', 23, 'expected 1 input and 1 output codes'),
    (_with(FIS, "[Input1]\nName='a'", "[Input1]\nName='a'\nColour=3"), 'fis', 12, "key 'Colour' is not supported"),
    (_with(FCL, 'METHOD : COG', 'METHOD : MEDIAN'), 'fcl', 17, "defuzzifier 'MEDIAN' is not supported"),
    (_with(FCL, 'ACCU : MAX', 'ACCU : AVERAGE'), 'fcl', 18, "aggregation 'AVERAGE' is not supported"),
    (_with(FCL, '  DEFAULT := nan;', '  LOCK : ALWAYS;'), 'fcl', 19, 'LOCK: expected PREVIOUS'),
    (_with(FCL, 'TERM high := Triangle 0 1 1;\nEND_FUZZIFY', 'TERM high := Smooth 0 1;\nEND_FUZZIFY'), 'fcl', 11,
     "term class 'Smooth'"),
    (_with(FCL, 'RULE 2 : if a is high', 'RULE 2 : if a is tall'), 'fcl', 25, "a has no term 'tall'"),
    (_with(FCL, 'FUZZIFY a\n', 'FUZZIFY b\n'), 'fcl', 8, "no input variable 'b'"),
    (_with(FCL, 'RULEBLOCK rules', 'RULESET rules'), 'fcl', 21, "unknown block 'RULESET'"),
    (_with(FCL, '  AND : MIN;', '  AND : MIN;\n  WEIGHT : 2;'), 'fcl', 23, "keyword 'WEIGHT' is not supported"),
])
def test_unsupported_or_wrong_is_refused_with_the_feature_and_the_line(tmp_path, text, extension, line, words):
    with pytest.raises(ValueError) as error:
        load_text(text, extension, tmp_path)
    message = str(error.value)
    assert message.startswith('%s:%d: ' % (tmp_path / ('file.' + extension), line)), message
    assert words in message, message


def test_a_fis_row_without_input_codes_is_skipped_and_named():
    """fuzzylite's FIS export writes a chained rule (FIS has no output propositions) as a row without input
    codes; fuzzylite's import cannot load such a rule and never fires it: the package skips it and says so."""
    path = os.path.join(EXAMPLES, 'mamdani', 'SimpleDimmerChained.fis')
    definition = load_definition(path)
    assert len(definition.engine.blocks[0].rules) == 3
    assert len(definition.notes) == 3 and all(note.startswith(path + ':') for note in definition.notes)


def _exportable():
    files = sorted(glob.glob(os.path.join(EXAMPLES, '**', '*.fis'), recursive=True))
    return files + sorted(glob.glob(os.path.join(CONFIG, '*.yaml')))


@pytest.mark.parametrize('path', _exportable(), ids=lambda p: os.path.relpath(p, os.path.dirname(os.path.dirname(p))))
def test_the_fis_writer_evaluates_in_fuzzylite_as_in_the_package(tmp_path, path):
    text = to_fis(load_definition(path).with_out_of_range('zero'))   # FIS has no lock-range for inputs
    target = tmp_path / 'export.fis'
    target.write_text(text)
    again = read_fis(text, str(target))
    at = points(again, 300)
    theirs = run_fuzzylite_file(str(target), [v.name for v in again.inputs], [v.name for v in again.outputs], at)
    controller = compile_definition(again)
    for point, row in zip(at, theirs):
        ours = controller.evaluate(*point)
        assert all(same(o, t) for o, t in zip(ours if isinstance(ours, tuple) else (ours,), row)), (point, ours, row)


def test_what_fis_cannot_say_is_refused_or_listed():
    with pytest.raises(ValueError, match='one rule block'):
        to_fis(load_definition(os.path.join(EXAMPLES, 'hybrid', 'tipper.fll')))
    servo = load_definition(os.path.join(CONFIG, 'servo.yaml'))
    with pytest.raises(ValueError, match='no lock-range for inputs'):
        to_fis(servo.with_out_of_range('clamp'))
    losses = fis_losses(servo)
    assert len(losses) == 2 and 'resolution 200' in losses[0] and 'law defaults' in losses[1]


def test_export_command_writes_fis_and_verifies(tmp_path, capsys):
    from tutorial_controller.lab.export_fll import run
    target = tmp_path / 'servo.fis'
    assert run(['--format', 'fis', '-o', str(target), '--verify']) == 0
    error = capsys.readouterr().err
    assert 'not in FIS: output out: resolution 200' in error and 'evaluation of the FIS on 1681 points' in error
    assert load_definition(str(target)).output.defuzzifier == ('Centroid', 100)


@pytest.mark.parametrize('mode', ['zero', 'clamp'])
@pytest.mark.parametrize('name', ['servo', 'air2_steering', 'air2_wheel_speed'])
def test_the_yaml_writer_gives_back_the_same_definition(name, mode):
    import yaml
    from tutorial_controller.fuzzy.formats.yaml_reader import definition_from_dict
    from tutorial_controller.fuzzy.formats.yaml_writer import to_yaml
    definition = load_definition(os.path.join(CONFIG, name + '.yaml')).with_out_of_range(mode)
    assert definition_from_dict(yaml.safe_load(to_yaml(definition))).digest == definition.digest


def test_the_yaml_and_fcl_writers_refuse_what_their_format_cannot_express():
    from tutorial_controller.fuzzy.formats.fcl_writer import to_fcl
    from tutorial_controller.fuzzy.formats.yaml_writer import to_yaml
    tipper = load_definition('/usr/share/doc/fuzzylite/examples/hybrid/tipper.fll')
    with pytest.raises(ValueError, match='YAML cannot express'):
        to_yaml(tipper)
    with pytest.raises(ValueError, match='FCL has no lock-range for inputs'):
        to_fcl(tipper)


def test_the_fcl_writer_round_trips_an_example():
    from tutorial_controller.fuzzy.formats.fcl_reader import read_fcl
    from tutorial_controller.fuzzy.formats.fcl_writer import fcl_losses, to_fcl
    definition = load_definition('/usr/share/doc/fuzzylite/examples/mamdani/SimpleDimmer.fll')
    again = read_fcl(to_fcl(definition))   # FCL has no resolution: fuzzylite's 100, and the writer says so
    assert to_fll(again) == to_fll(definition).replace('Centroid 200', 'Centroid 100')
    assert fcl_losses(definition) == ['output Power: resolution 200 (FCL has none; fuzzylite reads 100)']
