"""FLL export cross-checked by an independent engine: Debian's fuzzylite 6 command-line program."""
import os
import shutil
import subprocess

import numpy as np
import pytest

from tutorial_controller.fuzzy import compile_definition, load_definition, to_fll

SERVO_YAML = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'fuzzy', 'servo.yaml')
SERVO = load_definition(SERVO_YAML)
FUZZYLITE = shutil.which('fuzzylite')
TOLERANCE = 1e-3   # the budget; measured max difference: about 1e-9 (fuzzylite's printed decimals)


def fuzzylite_grid(definition, tmp_path, grid):
    """Runs `fuzzylite -i x.fll -of fld -d inputs.fld -o out.fld` on every (e, ce) of ``grid``."""
    fll, inputs, outputs = tmp_path / 'x.fll', tmp_path / 'inputs.fld', tmp_path / 'out.fld'
    fll.write_text(to_fll(definition))
    names = ' '.join(v.name for v in definition.inputs)
    inputs.write_text(names + '\n' + ''.join('%r %r\n' % (float(e), float(ce)) for e in grid for ce in grid))
    subprocess.run([FUZZYLITE, '-i', str(fll), '-of', 'fld', '-d', str(inputs), '-o', str(outputs),
                    '-decimals', '12'], check=True, capture_output=True, timeout=60)
    rows = [line.split() for line in outputs.read_text().splitlines() if line.strip()]
    assert rows[0] == names.split() + [definition.output.name]
    return np.array(rows[1:], dtype=float)


@pytest.mark.skipif(FUZZYLITE is None, reason='Debian package fuzzylite not installed')
@pytest.mark.parametrize('mode', ['zero', 'clamp'])
def test_export_evaluates_like_the_compiled_engine_on_the_41x41_grid(tmp_path, mode):
    definition = SERVO.with_out_of_range(mode)
    grid = np.linspace(-8.0, 8.0, 41)
    table = fuzzylite_grid(definition, tmp_path, grid)
    assert len(table) == 41 * 41
    controller = compile_definition(definition)
    ours = np.array([controller.evaluate(e, ce) for e, ce in table[:, :2]])
    difference = np.abs(ours - table[:, 2])
    assert difference.max() <= TOLERANCE, 'worst at %s' % table[difference.argmax()]
    # The modes really differ at the edge (and the check above covered both sides of it).
    outside = (np.abs(table[:, 0]) > 7) | (np.abs(table[:, 1]) > 7)
    if mode == 'zero':
        assert np.all(table[outside, 2] == 0.0)
    else:
        assert np.count_nonzero(table[outside, 2]) > 100


def test_fll_text_names_every_term_and_rule():
    text = to_fll(SERVO)
    assert text.startswith('Engine: servo\n')
    assert '  term: N Trapezoid -7.0 -7.0 -1.75 0.0' in text
    assert '  term: PB Triangle 1.75 3.5 3.5' in text
    assert '  defuzzifier: Centroid 200' in text and '  default: 0.0' in text
    assert text.count('  rule: ') == 9 and '  rule: if e is Z and ce is P then out is PS' in text
    assert 'lock-range: true' in to_fll(SERVO.with_out_of_range('clamp'))
    assert 'lock-range: true' not in text
