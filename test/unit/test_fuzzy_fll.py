"""FLL export cross-checked by an independent engine: Debian's fuzzylite 6 command-line program."""
import os
import shutil

import numpy as np
import pytest

from tutorial_controller.fuzzy import compile_definition, load_definition, to_fll
from tutorial_controller.lab.fuzzylite_cli import run_fuzzylite

SERVO_YAML = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'fuzzy', 'servo.yaml')
SERVO = load_definition(SERVO_YAML)
TOLERANCE = 1e-3   # the budget; measured max difference: 5e-13 (fuzzylite printed with 12 decimals)
# The independent cross-check must run, not skip: tools/setup.sh installs Debian's fuzzylite (apt-packages.txt).
assert shutil.which('fuzzylite'), 'the fuzzylite command is missing: run bash tools/setup.sh'
GRID = [(float(e), float(ce)) for e in np.linspace(-8.0, 8.0, 41) for ce in np.linspace(-8.0, 8.0, 41)]


@pytest.mark.parametrize('mode', ['zero', 'clamp'])
def test_export_evaluates_like_the_compiled_engine_on_the_41x41_grid(mode):
    definition = SERVO.with_out_of_range(mode)
    theirs = np.array(run_fuzzylite(definition, GRID))
    controller = compile_definition(definition)
    ours = np.array([controller.evaluate(e, ce) for e, ce in GRID])
    difference = np.abs(ours - theirs)
    assert difference.max() <= TOLERANCE, 'worst at %s' % (GRID[int(difference.argmax())],)
    # The modes really differ at the edge (and the check above covered both sides of it).
    outside = np.array([abs(e) > 7 or abs(ce) > 7 for e, ce in GRID])
    if mode == 'zero':
        assert np.all(theirs[outside] == 0.0)
    else:
        assert np.count_nonzero(theirs[outside]) > 100


def test_fll_text_names_every_term_and_rule():
    text = to_fll(SERVO)
    assert text.startswith('Engine: servo\n')
    assert '  term: N Trapezoid -7.0 -7.0 -1.75 0.0' in text
    assert '  term: PB Triangle 1.75 3.5 3.5' in text
    assert '  defuzzifier: Centroid 200' in text and '  default: 0.0' in text
    assert text.count('  rule: ') == 9 and '  rule: if e is Z and ce is P then out is PS' in text
    assert 'lock-range: true' in to_fll(SERVO.with_out_of_range('clamp'))
    assert 'lock-range: true' not in text


def test_export_command_writes_and_verifies(tmp_path, capsys):
    from tutorial_controller.lab.export_fll import run
    target = tmp_path / 'servo.fll'
    assert run([SERVO_YAML, '-o', str(target), '--out-of-range', 'clamp', '--verify']) == 0
    assert target.read_text() == to_fll(SERVO.with_out_of_range('clamp'))
    assert 'on 1681 points: max |difference|' in capsys.readouterr().err


def test_export_command_reports_a_bad_definition(tmp_path):
    from tutorial_controller.lab.export_fll import run
    with pytest.raises(SystemExit) as exit_info:
        run([str(tmp_path / 'missing.yaml')])
    assert exit_info.value.code == 2
