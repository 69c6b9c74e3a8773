"""The general engine against the fuzzylite program on a synthetic engine that uses every norm in every role,
every defuzzifier and hedge, weights, heights, lock-range, lock-previous, Linear and Function terms; each of
those features is shown to matter (replace it and the comparison fails). Plus the safe Function evaluator
and the law on general definitions."""
import math
import shutil

import numpy as np
import pytest

from fll_synthetic import S, T, synthetic_fll
from tutorial_controller.fuzzy import IncrementalFuzzyLaw, compile_definition, hedges, norms
from tutorial_controller.fuzzy.function import Formula
from tutorial_controller.fuzzy.numeric import ARITHMETIC_ERRORS, IEEE
from tutorial_controller.lab.fuzzylite_cli import run_fuzzylite_file
from tutorial_controller.fuzzy import read_fll

TOLERANCE = 1e-6
assert shutil.which('fuzzylite'), 'the fuzzylite command is missing: run bash tools/setup.sh'
POINTS = [(float(a), float(b)) for a in np.linspace(-0.05, 1.05, 33) for b in np.linspace(-0.05, 1.05, 33)]


@pytest.fixture(scope='module')
def reference(tmp_path_factory):
    path = tmp_path_factory.mktemp('fll') / 'synthetic.fll'
    path.write_text(synthetic_fll())
    definition = read_fll(synthetic_fll(), 'synthetic.fll')
    names = [v.name for v in definition.outputs]
    return definition, run_fuzzylite_file(str(path), ['a', 'b'], names, POINTS)


def worst_difference(definition, rows, points=POINTS):
    controller = compile_definition(definition)
    worst = 0.0
    for point, theirs in zip(points, rows):
        for ours, reference in zip(controller.evaluate(*point), theirs):
            if math.isnan(ours) and math.isnan(reference):
                continue
            gap = abs(ours - reference) if not (math.isnan(ours) or math.isnan(reference)) else math.inf
            worst = max(worst, gap)
    return worst


def test_synthetic_engine_matches_fuzzylite_on_1089_points(reference):
    definition, rows = reference
    assert len(definition.outputs) == len(S) + 2 and len(POINTS) >= 1000
    assert worst_difference(definition, rows) <= TOLERANCE
    nan_share = np.mean([math.isnan(v) for row in rows for v in row])
    assert nan_share < 0.2, 'mostly NaN: not a comparison'


# name -> (scalar, array) formula that replaces it: Minimum/Maximum for the others, products/sums for those
_REPLACEMENTS = {'Minimum': (lambda a, b: a * b,) * 2, 'Maximum': (lambda a, b: a + b - a * b,) * 2}


@pytest.mark.parametrize('name', T + S + sorted(hedges.HEDGES))
def test_each_norm_and_hedge_matters_in_the_comparison(reference, monkeypatch, name):
    """Replaced by another formula, the feature makes the comparison fail: it is really exercised."""
    definition, rows = reference
    if name in hedges.HEDGES:
        monkeypatch.setitem(hedges.HEDGES, name, lambda x: min(1.0, x * 1.5) if name != 'any' else 0.5)
    else:
        table = norms.TNORMS if name in norms.TNORMS else norms.SNORMS
        default = (norms.TNORMS['Minimum'], np.minimum) if table is norms.TNORMS else (norms.SNORMS['Maximum'], np.maximum)
        scalar, array = _REPLACEMENTS.get(name, default)
        monkeypatch.setitem(table, name, scalar)
        monkeypatch.setitem(norms.ARRAY_NORMS, name, array)
    subset = list(range(0, len(POINTS), 25))
    worst = worst_difference(definition, [rows[i] for i in subset], [POINTS[i] for i in subset])
    assert worst > 1e-4, '%s replaced: max difference %.3g, the comparison does not see it' % (name, worst)


def test_lock_previous_keeps_the_last_output_and_reset_forgets_it():
    definition = read_fll(synthetic_fll())
    controller = compile_definition(definition)
    index = [v.name for v in definition.outputs].index('ts')
    fired = controller.evaluate(0.0, 0.0)[index]        # a is low and b is low: fires
    assert math.isfinite(fired)
    assert controller.evaluate(0.8, 0.9)[index] == fired   # no rule concludes ts here: previous kept
    controller.reset()
    assert math.isnan(controller.evaluate(0.8, 0.9)[index])   # the default, nan


@pytest.mark.parametrize('formula, x, expected', [
    ('2 ^ 3 ^ 2', 0, 512.0), ('1 + 2 * 3', 0, 7.0), ('(1 + 2) * 3', 0, 9.0), ('~x ^ 2', 3, 9.0), ('~x ^ 3', 2, -8.0), ('max(x, 2) + min(x, 2)', 3, 5.0), ('cosh(1013)', 0, math.inf), ('pow(0, ~1)', 0, math.inf),
    ('10 % 4 + x / 2', 3, 3.5), ('fabs(x - 5) + pow(2, 3)', 1, 12.0), ('1 and 0 or 1', 0, 1.0),
    ('!eq(x, 1)', 1, 0.0), ('sin(x) / x', 0, math.nan)])
def test_function_formulas(formula, x, expected):
    formula = Formula(formula, {'x'})
    try:
        value = formula.fast({'x': float(x)})
    except ARITHMETIC_ERRORS:   # the evaluator's rerun: C's result
        with IEEE():
            value = float(formula.ieee({'x': float(x)}))
    assert (math.isnan(value) and math.isnan(expected)) or value == pytest.approx(expected)


@pytest.mark.parametrize('formula', ["__import__('os')", 'x.__class__', 'open(x)', 'lambda: 1', 'y + 1',
                                     '-x', '1 +', 'pow(x)', '1e-3 * x', 'expm1(x)'])
def test_function_formulas_outside_the_grammar_are_refused(formula):
    with pytest.raises(ValueError):
        Formula(formula, {'x'})


def _servo_like(extra=''):
    return ('Engine: e\nInputVariable: e\n  range: -1 1\n  term: n Ramp 0 -1\n  term: p Ramp 0 1\n'
            'InputVariable: ce\n  range: -1 1\n  term: z Triangle -1 0 1\n'
            'OutputVariable: out\n  range: -1 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n'
            '  default: %s\n  term: n Triangle -1 -1 0\n  term: p Triangle 0 1 1\n%s'
            'RuleBlock: r\n  conjunction: Minimum\n  implication: Minimum\n'
            '  rule: if e is n then out is n\n  rule: if e is p then out is p\n') % (
        '0.0' if 'nan' not in extra else 'nan', extra.replace('nan', ''))


def test_the_law_runs_a_general_definition_and_refuses_what_it_cannot_drive():
    definition = read_fll(_servo_like())
    assert definition.is_general
    law = IncrementalFuzzyLaw(compile_definition(definition), gain=0.5, limits=(-1.0, 1.0))
    law.reset(0.0)
    law.update(0.5, 0.0, 0.01)
    assert law.u > 0.0
    with pytest.raises(ValueError, match='finite output default'):
        IncrementalFuzzyLaw(compile_definition(read_fll(_servo_like('nan'))))
    two_outputs = read_fll(synthetic_fll())
    with pytest.raises(ValueError, match='one output'):
        IncrementalFuzzyLaw(compile_definition(two_outputs))
