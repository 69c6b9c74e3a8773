"""The compiled fuzzy engine: memberships, rules, symmetry, out-of-range modes, exactness, speed path."""
import math
import os
import random
import threading

import numpy as np
import pytest
import yaml

import copy

from tutorial_controller.fuzzy.formats.yaml_reader import definition_from_dict
from tutorial_controller.fuzzy import CompiledController, compile_definition, load_definition
from tutorial_controller.fuzzy.general_controller import GeneralController
from tutorial_controller.lab.skfuzzy_model import build_skfuzzy

pytestmark = pytest.mark.filterwarnings('ignore::DeprecationWarning')   # skfuzzy's np.maximum call
SERVO_YAML = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'fuzzy', 'servo.yaml')
SERVO = load_definition(SERVO_YAML)
SERVO_CLAMP = SERVO.with_out_of_range('clamp')
GRID = np.linspace(-8.0, 8.0, 41)
# Input values where exactly one term of e (and of ce) is fully on: N, Z, P.
ONLY = {'N': -3.5, 'Z': 0.0, 'P': 3.5}
TABLE_1 = {('N', 'N'): 'NB', ('N', 'Z'): 'NS', ('N', 'P'): 'Z', ('Z', 'N'): 'NS', ('Z', 'Z'): 'Z',
           ('Z', 'P'): 'PS', ('P', 'N'): 'Z', ('P', 'Z'): 'PS', ('P', 'P'): 'PB'}


with open(SERVO_YAML) as _f:
    SERVO_RAW = yaml.safe_load(_f)


def own_membership(spec, x):
    """fuzzylite's triangle/trapezoid at x, from the YAML list [shape, vertices...]: linear interpolation
    through the vertices (a shoulder, a == b or c == d, is 1 up to its end), 0 outside [a, d]."""
    kind, vertices = spec[0], [float(v) for v in spec[1:]]
    a, b, c, d = (vertices[0], vertices[1], vertices[1], vertices[2]) if kind == 'triangle' else vertices
    if not a <= x <= d:
        return 0.0
    return float(np.interp(x, [a, b, c, d], [0.0 if a < b else 1.0, 1.0, 1.0, 0.0 if c < d else 1.0]))


def own_evaluation(raw, inputs, out_of_range, output_curves=None):
    """The definition evaluated from its YAML alone, the textbook way, sharing nothing with the engine:
    memberships of each input (zeroed or clamped out of range), each rule's min, the max per output
    term, then fuzzylite's centroid over the output's sampled midpoints (``output_curves``: own_output_curves'
    result, computed once). Returns (strengths, output)."""
    memberships = []
    for variable, x in zip(raw['inputs'], inputs):
        low, high = variable['range']
        if not low <= x <= high:
            if out_of_range == 'zero':
                memberships.append({name: 0.0 for name in variable['terms']})
                continue
            x = min(max(x, low), high)
        memberships.append({name: own_membership(spec, x) for name, spec in variable['terms'].items()})
    strengths = {name: 0.0 for name in raw['output']['terms']}
    for rule in raw['rules']:
        degree = min(mu[term] for mu, term in zip(memberships, rule[:-1]))
        strengths[rule[-1]] = max(strengths[rule[-1]], degree)
    xs, curves = output_curves or own_output_curves(raw)
    levels = np.array([[strengths[name]] for name in raw['output']['terms']])
    aggregated = np.minimum(curves, levels).max(axis=0)
    area = aggregated.sum()
    output = float((xs * aggregated).sum() / area) if area > 0 else raw['output']['default']
    return [strengths[name] for name in raw['output']['terms']], output


def own_output_curves(raw):
    """The output's sample midpoints and each term's membership there (one row per term)."""
    low, high = raw['output']['range']
    n = raw['resolution']
    xs = low + (np.arange(n) + 0.5) * (high - low) / n
    return xs, np.array([[own_membership(spec, x) for x in xs] for spec in raw['output']['terms'].values()])


def sampled_centroid(vertices, low=-3.5, high=3.5, n=200):
    """Centroid of one fully-fired triangle (a, b, c) over fuzzylite's 200 midpoints, computed directly."""
    a, b, c = vertices
    xs = low + (np.arange(n) + 0.5) * (high - low) / n
    rising = (xs - a) / (b - a) if b > a else np.ones(n)
    falling = (c - xs) / (c - b) if c > b else np.ones(n)
    mu = np.clip(np.minimum(rising, falling), 0.0, 1.0)
    return float((xs * mu).sum() / mu.sum())


@pytest.mark.parametrize('x, expected', [(-7.0, 1.0), (-1.75, 1.0), (-0.875, 0.5), (0.0, 0.0), (1.0, 0.0)])
def test_negative_term_at_its_breakpoints(x, expected):
    assert SERVO.inputs[0].terms['N'].membership(x) == pytest.approx(expected)


@pytest.mark.parametrize('x, expected', [(-1.75, 0.0), (-0.875, 0.5), (0.0, 1.0), (0.4375, 0.75), (1.75, 0.0)])
def test_zero_term_at_its_breakpoints(x, expected):
    assert SERVO.inputs[1].terms['Z'].membership(x) == pytest.approx(expected)


@pytest.mark.parametrize('x, expected', [(0.0, 0.0), (0.875, 0.5), (1.75, 1.0), (7.0, 1.0), (-1.0, 0.0)])
def test_positive_term_at_its_breakpoints(x, expected):
    assert SERVO.inputs[0].terms['P'].membership(x) == pytest.approx(expected)


def test_output_terms_at_their_breakpoints():
    terms = SERVO.output.terms
    assert terms['NB'].membership(-3.5) == 1.0 and terms['NB'].membership(-1.75) == 0.0
    assert terms['NS'].membership(-1.75) == 1.0 and terms['NS'].membership(-2.625) == 0.5
    assert terms['PB'].membership(3.5) == 1.0 and terms['PS'].membership(0.875) == 0.5


@pytest.mark.parametrize('e_term, ce_term', sorted(TABLE_1))
def test_each_rule_firing_alone(e_term, ce_term):
    controller = compile_definition(SERVO)
    strengths = controller.firing_strengths(ONLY[e_term], ONLY[ce_term])
    names = SERVO.output.term_names
    expected = TABLE_1[(e_term, ce_term)]
    assert [names[i] for i, s in enumerate(strengths) if s > 0] == [expected]
    assert strengths[names.index(expected)] == 1.0
    out = controller.evaluate(ONLY[e_term], ONLY[ce_term])
    assert out == pytest.approx(sampled_centroid(SERVO.output.terms[expected].params), abs=1e-12)


def test_a_fully_fired_big_term_has_fuzzylites_sampled_centroid():
    # fuzzylite 6 prints -2.91655 for (e, ce) = (-7, -7); the continuous centroid would be -2.91667.
    assert compile_definition(SERVO).evaluate(-7.0, -7.0) == pytest.approx(-2.91655, abs=1e-9)


def test_symmetry_on_the_grid():
    controller = compile_definition(SERVO)
    for e in GRID:
        for ce in GRID:
            assert controller.evaluate(-e, -ce) == pytest.approx(-controller.evaluate(e, ce), abs=1e-12)


def test_compiled_equals_an_independent_evaluation():
    """Firing strengths and output against own_evaluation (the YAML, evaluated here from scratch): on a
    grid through the breakpoints, just outside the ranges, and at random points, in both out-of-range modes."""
    rng = random.Random(3)
    edges = [-7.01, -7.0, -1.75, -0.875, 0.0, 0.4375, 1.75, 7.0, 7.01]
    points = [(e, ce) for e in GRID[::2] for ce in GRID[::2]] + [(e, ce) for e in edges for ce in edges]
    points += [(rng.uniform(-8, 8), rng.uniform(-8, 8)) for _ in range(300)]
    curves = own_output_curves(SERVO_RAW)
    for definition, mode in ((SERVO, 'zero'), (SERVO_CLAMP, 'clamp')):
        controller = compile_definition(definition)
        for p in points:
            strengths, output = own_evaluation(SERVO_RAW, p, mode, curves)
            assert controller.firing_strengths(*p) == pytest.approx(strengths, abs=1e-12), (mode, p)
            assert controller.evaluate(*p) == pytest.approx(output, abs=1e-12), (mode, p)


def test_the_independent_evaluation_is_not_the_engine_in_disguise():
    # a rule's consequent changed in the YAML moves own_evaluation off the shipped controller
    raw = yaml.safe_load(open(SERVO_YAML))
    raw['rules'][0] = ['N', 'N', 'Z']
    assert own_evaluation(raw, (-3.5, -3.5), 'zero')[1] == pytest.approx(0.0, abs=1e-12)
    assert compile_definition(SERVO).evaluate(-3.5, -3.5) < -2.0


def test_zero_mode_fires_nothing_outside_the_range():
    controller = compile_definition(SERVO)
    for e, ce in [(-8.0, 0.0), (0.0, 7.01), (7.5, 7.5), (-7.2, 3.0)]:
        assert controller.firing_strengths(e, ce) == [0.0] * 5
        assert controller.evaluate(e, ce) == SERVO.default == 0.0
    assert controller.evaluate(6.99, 0.0) == pytest.approx(1.75)   # just inside: P fires


def test_clamp_mode_evaluates_at_the_range_end():
    controller = compile_definition(SERVO_CLAMP)
    for e, ce in [(-8.0, 0.0), (0.5, 9.0), (7.5, -7.5), (-100.0, -100.0)]:
        clamped = (min(max(e, -7.0), 7.0), min(max(ce, -7.0), 7.0))
        assert controller.evaluate(e, ce) == controller.evaluate(*clamped)
    assert controller.evaluate(-8.0, 0.0) == pytest.approx(-1.75)


def test_a_nan_input_gives_what_the_general_engine_gives():
    """fuzzylite's Minimum skips NaN: with e NaN the rules fire on ce alone (the servers hold on NaN)."""
    value = compile_definition(SERVO).evaluate(float('nan'), 0.0)
    assert value == GeneralController(SERVO).evaluate(float('nan'), 0.0) and math.isfinite(value)


def _near_breakpoints(definition):
    """Every vertex of every input term, and points 1e-7 .. 1e-5 either side of it (where fuzzylite's
    1e-6 tolerance decides), plus a grid over and beyond each range."""
    axes = []
    for variable in definition.inputs:
        values = set(np.linspace(variable.low - 1.0, variable.high + 1.0, 23).tolist())
        for term in variable.terms.values():
            for vertex in term.params:
                for offset in (0.0, 1e-7, 5e-7, 9.9e-7, 1e-6, 1.01e-6, 2e-6, 1e-5):
                    values.update((vertex - offset, vertex + offset))
        axes.append(sorted(values))
    return axes


@pytest.mark.parametrize('definition', [SERVO, SERVO_CLAMP], ids=['zero', 'clamp'])
def test_the_fast_path_is_bit_identical_to_the_general_engine(definition):
    fast, general = compile_definition(definition), GeneralController(definition)
    assert isinstance(fast, CompiledController)
    first, second = _near_breakpoints(definition)
    points = [(e, ce) for e in first for ce in second[::3]] + [(e, ce) for e in first[::3] for ce in second]
    assert len(points) > 5000
    different = [(p, fast.evaluate(*p), general.evaluate(*p)) for p in points
                 if repr(fast.evaluate(*p)) != repr(general.evaluate(*p))]
    assert not different, different[:5]


def test_compiled_matches_scikit_fuzzy_compute_in_clamp_mode():
    """skfuzzy integrates the clipped curves continuously; fuzzylite samples 200 midpoints. On this
    controller the two differ by at most ~2e-4 (measured 1.6e-4), well inside the 1e-3 budget."""
    from skfuzzy import control as ctrl
    system, _, _ = build_skfuzzy(SERVO_CLAMP)
    simulation = ctrl.ControlSystemSimulation(system)
    controller = compile_definition(SERVO_CLAMP)
    worst = 0.0
    for e in GRID[::2]:
        for ce in GRID[::2]:
            simulation.input['e'], simulation.input['ce'] = e, ce
            simulation.compute()
            worst = max(worst, abs(simulation.output['out'] - controller.evaluate(e, ce)))
    assert worst < 1e-3


def test_scikit_fuzzy_has_no_zero_mode():
    """Why the param exists: skfuzzy clamps an out-of-range input, fuzzylite (the original) fires nothing."""
    from skfuzzy import control as ctrl
    system, _, _ = build_skfuzzy(SERVO)
    simulation = ctrl.ControlSystemSimulation(system)
    simulation.input['e'], simulation.input['ce'] = -8.0, 0.0
    simulation.compute()
    assert simulation.output['out'] == pytest.approx(-1.75, abs=1e-3)
    assert compile_definition(SERVO).evaluate(-8.0, 0.0) == 0.0


def test_compile_is_cached_by_digest_and_thread_safe():
    assert compile_definition(SERVO) is compile_definition(load_definition(SERVO_YAML))
    assert compile_definition(SERVO) is not compile_definition(SERVO_CLAMP)
    controller = compile_definition(SERVO)
    points = [(e, ce) for e in GRID for ce in GRID]
    expected = [controller.evaluate(*p) for p in points]
    mismatches = []

    def worker(order):
        for index in order:
            if controller.evaluate(*points[index]) != expected[index]:
                mismatches.append(index)
    orders = [list(range(len(points))), list(reversed(range(len(points))))]
    threads = [threading.Thread(target=worker, args=(order,)) for order in orders * 2]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert mismatches == []


def test_product_and_three_inputs_take_the_generic_path():
    raw = copy.deepcopy(SERVO_RAW)
    raw['and'] = 'product'
    product = compile_definition(definition_from_dict(raw))
    mu_e, mu_ce = 0.5, 0.75   # e = -0.875: N 0.5, Z 0.5; ce = 0.4375: Z 0.75, P 0.25
    strengths = product.firing_strengths(-0.875, 0.4375)
    names = SERVO.output.term_names
    assert strengths[names.index('NS')] == pytest.approx(mu_e * mu_ce)
    raw = copy.deepcopy(SERVO_RAW)
    raw['inputs'].append({'name': 'bias', 'range': [-1, 1],
                          'terms': {'whole': ['trapezoid', -1, -1, 1, 1]}})
    raw['rules'] = [row[:2] + ['whole', row[2]] for row in raw['rules']]
    three = CompiledController(definition_from_dict(raw))
    servo = compile_definition(SERVO)
    for e, ce in [(0.5, 0.3), (-2.0, 1.0), (3.0, -0.2)]:
        assert three.evaluate(e, ce, 0.0) == pytest.approx(servo.evaluate(e, ce), abs=1e-12)
    with pytest.raises(TypeError):
        three.evaluate(0.5, 0.3)
    assert math.isfinite(three.evaluate(0.5, 0.3, 0.99))
