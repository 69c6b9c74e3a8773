"""Fuzzy benchmarks for the bench command (``bench.BENCHES``): they print what they measured.

* ``fuzzy_inference``: per-call time of scikit-fuzzy's stock ``ControlSystemSimulation.compute()``
  (cache on and off) against the package's compiled evaluation, side by side on the same inputs, with the
  ratio; and the largest difference between the two on those inputs. Also the compiled fast path against
  the general FLL engine (``fuzzy.general_controller``) on the same servo controller, timed alternately call by call.
* ``fuzzy_against_fuzzylite``: the package's general engine and its fast path against ``fuzzylite benchmark``
  (Debian's fuzzylite 6.0, C++) per evaluation on the same engines and points, rounds alternating between
  the two in one run, the fastest run of each side; the ratios to fuzzylite, and the largest difference
  from fuzzylite's outputs there.
* ``fuzzy_code_generation``: what generating the engine's code buys (``fuzzy.codegen``): the general
  engine's generated function against the same engine walked term by term, norm by norm and rule by rule
  (``_interpreter``, here only: the model's own term methods, norms, hedges and defuzzifiers), per
  evaluation on the engines of ``fuzzy_against_fuzzylite``, alternating, and the largest difference.
* ``fuzzy_eight_per_tick``: eight controllers per control tick (AIR-2 runs eight), stock vs compiled:
  the time of one tick and whether 100 Hz fits.
* ``fuzzy_memory``: RSS growth over many compiled evaluations, and per rebuild of a scikit-fuzzy
  system every step (what porting the original's engine-per-step literally would do).
* ``fuzzy_goal_switch_latency`` and ``fuzzy_server_loop_100hz``: FuzzyServer (fuzzycontrol.launch) through
  the servo bench's own measurements (``servo_bench.measure_goal_switches``, ``servo_bench.run_loop``):
  goal-switch latency, command period, CPU and RSS growth.
* ``fuzzy_server_soak_10min``: FuzzyServer's RSS over ten minutes of control on sim time (``servo_bench.run_soak``).

Times are wall-clock medians on a shared machine: noisy, compare the ratio rather than the absolutes.
"""
import gc
import random
import statistics
import time

from tutorial_controller.fuzzy import compile_definition, load_definition, package_definition_path, read_fll, to_fll
from tutorial_controller.fuzzy.general_controller import GeneralController
from tutorial_controller.lab import processes, servo_bench
from tutorial_controller.lab.skfuzzy_model import build_skfuzzy


def _inputs(count, seed=7):
    """Inputs a servo loop sees: errors over the range, small changes of error (all distinct)."""
    rng = random.Random(seed)
    return [(rng.uniform(-3.0, 3.0), rng.uniform(-0.2, 0.2)) for _ in range(count)]


def _per_call_us(function, points):
    """Median, p99 (us) of single timed calls (includes ~0.1 us of timer overhead)."""
    times = []
    clock = time.perf_counter_ns
    for point in points:
        start = clock()
        function(*point)
        times.append((clock() - start) / 1000.0)
    times.sort()
    return statistics.median(times), times[int(0.99 * (len(times) - 1))]


def _stock_evaluator(definition, cache=True):
    from skfuzzy import control as ctrl
    system, antecedents, consequent = build_skfuzzy(definition)
    simulation = ctrl.ControlSystemSimulation(system, cache=cache)
    names = [a.label for a in antecedents]
    out = consequent.label

    def evaluate(*values):
        for name, value in zip(names, values):
            simulation.input[name] = value
        simulation.compute()
        return simulation.output.get(out, definition.default)
    return evaluate


def _servo(definition=None):
    return definition or load_definition(package_definition_path('servo')).with_out_of_range('clamp')


def fuzzy_inference(stock_calls=300, compiled_calls=20000, general_calls=2000, definition=None):
    """Per-call inference: stock scikit-fuzzy compute() vs the compiled evaluation, same servo inputs."""
    import warnings
    warnings.filterwarnings('ignore', category=DeprecationWarning)   # skfuzzy's np.maximum call
    definition = _servo(definition)   # clamp: the mode both engines share
    compiled = compile_definition(definition)
    stock = _stock_evaluator(definition)
    stock_uncached = _stock_evaluator(definition, cache=False)
    points = _inputs(stock_calls)
    difference = max(abs(stock(*p) - compiled.evaluate(*p)) for p in points[:100])
    stock_median, stock_p99 = _per_call_us(stock, points)
    uncached_median, _ = _per_call_us(stock_uncached, points[: stock_calls // 2])
    compiled_median, compiled_p99 = _per_call_us(compiled.evaluate, _inputs(compiled_calls, seed=8))
    general = GeneralController(read_fll(to_fll(definition)))
    side = [_per_call_us(f, _inputs(general_calls, seed=11)) for f in (compiled.evaluate, general.evaluate) * 2]
    fast_us, general_us = (statistics.median([side[i][0], side[i + 2][0]]) for i in (0, 1))
    return {
        'skfuzzy_compute_median_us': round(stock_median, 1), 'skfuzzy_compute_p99_us': round(stock_p99, 1),
        'skfuzzy_compute_cache_off_median_us': round(uncached_median, 1),
        'compiled_median_us': round(compiled_median, 2), 'compiled_p99_us': round(compiled_p99, 2),
        'speedup_median': round(stock_median / compiled_median, 1),
        'max_abs_difference_compiled_vs_skfuzzy': float('%.3g' % difference),
        'side_by_side_fast_path_median_us': round(fast_us, 2), 'side_by_side_general_fll_median_us': round(general_us, 1),
        'general_over_fast_ratio': round(general_us / fast_us, 1),
        'calls': {'skfuzzy': stock_calls, 'compiled': compiled_calls, 'side_by_side': 4 * general_calls},
    }


# The chapter's servo (its FLL export), fuzzylite's own examples of a Takagi-Sugeno and a hybrid engine.
AGAINST_FUZZYLITE = ('config/fuzzy/servo.fll', 'takagi-sugeno/approximation.fll', 'hybrid/tipper.fll',
                     'mamdani/SimpleDimmer.fll', 'tsukamoto/tsukamoto.fll')


def _engine_path(name):
    from tutorial_controller.resources import package_file
    if name.startswith('config/'):
        return package_file(*name.split('/'))
    return '/usr/share/doc/fuzzylite/examples/' + name


def fuzzy_against_fuzzylite(count=1000, rounds=5, runs=5):
    """The general engine and the fast path against fuzzylite 6.0's benchmark, us per evaluation, same
    engines and points, alternating rounds in one run (the fastest run over the points of each side: the
    machine's other load only ever slows a run down)."""
    from tutorial_controller.lab.fuzzylite_cli import benchmark, largest_difference, run_fuzzylite_file
    results = {}
    for name in AGAINST_FUZZYLITE:
        path = _engine_path(name)
        definition = load_definition(path)
        rng = random.Random(12)
        points = [tuple(rng.uniform(v.low, v.high) for v in definition.inputs) for _ in range(count)]
        fast = compile_definition(definition)
        sides = {'fuzzylite': [], 'general': [], 'fast_path': []}
        for _ in range(rounds):   # per run over all the points: fuzzylite's own figures and ours alike
            sides['fuzzylite'] += [t / 1000.0 for t in benchmark(path, [v.name for v in definition.inputs], points, runs)]
            for side, make in (('general', lambda: GeneralController(definition)), ('fast_path', lambda: fast)):
                if side == 'fast_path' and fast.stateful:
                    continue
                controller = make()
                for _ in range(runs):
                    start = time.perf_counter()
                    for point in points:
                        controller.evaluate(*point)
                    sides[side].append((time.perf_counter() - start) / count * 1e6)
        theirs = run_fuzzylite_file(path, [v.name for v in definition.inputs], [v.name for v in definition.outputs],
                                    points)
        worst = largest_difference(GeneralController(definition), points, theirs)
        figures = {side + '_us': round(min(times), 2) for side, times in sides.items() if times}
        figures['general_over_fuzzylite'] = round(figures['general_us'] / figures['fuzzylite_us'], 2)
        if 'fast_path_us' in figures:
            figures['fast_path_over_fuzzylite'] = round(figures['fast_path_us'] / figures['fuzzylite_us'], 2)
        figures['max_abs_difference_from_fuzzylite'] = float('%.3g' % worst)
        results[name] = figures
    return dict(results, points=count, rounds=rounds, runs_per_round=runs)


def _interpreter(definition):
    """``evaluate(*inputs)`` walking ``definition``'s engine as fuzzylite's objects do, without generated
    code: for the rule blocks with General activation and the outputs without lock-previous that the
    benched engines have (the measure of what code generation buys, not an evaluator of the package)."""
    from tutorial_controller.fuzzy.codegen import clip_outputs
    from tutorial_controller.fuzzy.defuzzifiers import (INTEGRAL_DEFUZZIFIERS, ClipCentroid, SampledOutput,
                                                        activation_degree, weighted)
    from tutorial_controller.fuzzy.hedges import HEDGES
    from tutorial_controller.fuzzy.norms import SNORMS, TNORMS
    from tutorial_controller.fuzzy.numeric import MACHEPS, bound
    from tutorial_controller.fuzzy.rules import Proposition
    engine = definition.engine
    clip = {i: ClipCentroid(engine.outputs[i]) for i in clip_outputs(engine)}
    sampled = {i: SampledOutput(o, list(o.terms.values())) for i, o in enumerate(engine.outputs)
               if o.defuzzifier[0] in INTEGRAL_DEFUZZIFIERS and i not in clip}

    def degree(node, block, x, state, fired):
        if isinstance(node, Proposition):
            variable = (engine.outputs if node.output else engine.inputs)[node.index]
            if node.term is None:
                value = 1.0
            elif node.output:
                value = activation_degree(fired[node.index], variable.terms[node.term],
                                          SNORMS.get(variable.aggregation))
            else:
                value = variable.terms[node.term].value(x[node.index], state)
            for hedge in reversed(node.hedges):
                value = HEDGES[hedge](value) if hedge != 'any' else value
            return value
        norm = TNORMS[block.conjunction] if node[0] == 'and' else SNORMS[block.disjunction]
        return norm(degree(node[1], block, x, state, fired), degree(node[2], block, x, state, fired))

    def evaluate(*inputs):
        x = [bound(float(v), i.low, i.high) if i.lock_range else float(v) for v, i in zip(inputs, engine.inputs)]
        named = dict(zip((v.name for v in engine.inputs), x))
        named.update((v.name, float('nan')) for v in engine.outputs)
        state = (x, named)
        fired = [[] for _ in engine.outputs]
        for block in engine.blocks:
            for rule in block.rules:
                d = rule.weight * degree(rule.antecedent, block, x, state, fired)
                if d >= MACHEPS:
                    for proposition in rule.conclusions:
                        for hedge in reversed(proposition.hedges):
                            d = HEDGES[hedge](d)
                        output = engine.outputs[proposition.index]
                        fired[proposition.index].append((output.terms[proposition.term], d, block.implication))
        values = []
        for index, output in enumerate(engine.outputs):
            activated = fired[index]
            if not activated:
                value = output.default
            elif index in clip:
                levels = [0.0] * len(output.terms)
                for term, d, _ in activated:
                    position = output.term_names.index(term.name)
                    levels[position] = max(levels[position], d)
                value = clip[index].defuzzify(levels)
            elif index in sampled:
                value = sampled[index].defuzzify(activated, state)
            else:
                value = weighted(output.defuzzifier[0], output.defuzzifier[1], output, activated, state)
            values.append(bound(value, output.low, output.high) if output.lock_range else value)
            named[output.name] = values[-1]
        return values[0] if len(values) == 1 else tuple(values)
    return evaluate


def fuzzy_code_generation(count=1000, rounds=5):
    """The general engine's generated code against the same engine walked object by object, us per
    evaluation, alternating rounds over the same points (the fastest round of each), and the ratio."""
    results = {}
    for name in AGAINST_FUZZYLITE:
        definition = load_definition(_engine_path(name))
        rng = random.Random(12)
        points = [tuple(rng.uniform(v.low, v.high) for v in definition.inputs) for _ in range(count)]
        generated, walked = GeneralController(definition), _interpreter(definition)
        worst = 0.0
        for point in points:
            for a, b in zip(*(v if isinstance(v, tuple) else (v,) for v in (generated.evaluate(*point),
                                                                             walked(*point)))):
                worst = max(worst, 0.0 if a == b or (a != a and b != b) else abs(a - b))
        sides = {'generated': [], 'walked': []}
        for _ in range(rounds):
            for side, evaluate in (('generated', generated.evaluate), ('walked', walked)):
                start = time.perf_counter()
                for point in points:
                    evaluate(*point)
                sides[side].append((time.perf_counter() - start) / count * 1e6)
        figures = {side + '_us': round(min(times), 2) for side, times in sides.items()}
        figures['walked_over_generated'] = round(figures['walked_us'] / figures['generated_us'], 1)
        figures['max_abs_difference'] = float('%.3g' % worst)
        results[name] = figures
    return dict(results, points=count, rounds=rounds)


def fuzzy_eight_per_tick(ticks=50, definition=None):
    """Eight fuzzy controllers per control tick (one simulation each): stock scikit-fuzzy vs compiled."""
    import warnings
    warnings.filterwarnings('ignore', category=DeprecationWarning)
    definition = _servo(definition)
    stock = [_stock_evaluator(definition) for _ in range(8)]   # one simulation each: no shared state
    compiled = [compile_definition(definition) for _ in range(8)]
    points = _inputs(8 * ticks, seed=9)

    def tick_times(evaluators, count):
        times = []
        for tick in range(count):
            start = time.perf_counter()
            for index, evaluate in enumerate(evaluators):
                evaluate(*points[(tick * 8 + index) % len(points)])
            times.append((time.perf_counter() - start) * 1e3)
        return statistics.median(times)
    stock_ms = tick_times(stock, ticks)
    compiled_ms = tick_times([c.evaluate for c in compiled], ticks * 20)
    return {'skfuzzy_8_controllers_tick_median_ms': round(stock_ms, 2),
            'compiled_8_controllers_tick_median_ms': round(compiled_ms, 4),
            'skfuzzy_fits_100hz': stock_ms < 10.0, 'compiled_fits_100hz': compiled_ms < 10.0}


def _rss_kb():
    import psutil
    return psutil.Process().memory_info().rss / 1024.0


def fuzzy_memory(evaluations=200000, rebuilds=100, definition=None):
    """RSS growth: compiled evaluations vs rebuilding a scikit-fuzzy system every step."""
    import warnings
    warnings.filterwarnings('ignore', category=DeprecationWarning)
    definition = _servo(definition)
    compiled = compile_definition(definition)
    points = _inputs(1000, seed=10)
    for point in points:   # warm up allocator pools before the baseline
        compiled.evaluate(*point)
    gc.collect()
    before = _rss_kb()
    for i in range(evaluations):
        compiled.evaluate(*points[i % 1000])
    gc.collect()
    compiled_growth = _rss_kb() - before
    stock_first = _stock_evaluator(definition)   # imports and first-build costs outside the measurement
    stock_first(0.1, 0.0)
    gc.collect()
    before = _rss_kb()
    for i in range(rebuilds):
        _stock_evaluator(definition)(*points[i])
    gc.collect()
    rebuild_growth = _rss_kb() - before
    return {'compiled_rss_growth_kb': round(compiled_growth, 1), 'compiled_evaluations': evaluations,
            'skfuzzy_rebuild_per_step_rss_growth_kb_per_step': round(rebuild_growth / rebuilds, 1),
            'skfuzzy_rebuilds': rebuilds,
            'compiled_evaluations_equivalent_at_100hz_min': round(evaluations / 100.0 / 60.0, 1)}


def fuzzy_goal_switch_latency():
    """/cmd_pos publish -> first /control/error with the new setpoint, through FuzzyClient, at 100 Hz,
    sim time at real-time factor 1 (fuzzycontrol.launch)."""

    from tutorial_controller.msg import FuzzyControlActionResult
    with processes.Running(processes.start_launch('fuzzycontrol.launch', real_time_factor='1')):
        return dict(servo_bench.measure_goal_switches(action='fuzzy_control', result_class=FuzzyControlActionResult),
                    server='FuzzyServer (ros1.servo.server goal callback)')


def fuzzy_server_loop_100hz():
    """FuzzyServer's command period at 100 Hz (wall time), CPU and RSS growth over servo_bench.LOOP_SECONDS with
    a goal switch every 5 s, RSS extrapolated linearly to 10 minutes."""

    return servo_bench.run_loop(100.0, servo_bench.LOOP_SECONDS, switch_every=5.0, launch_file='fuzzycontrol.launch',
                          server_node='/FuzzyServer', action='fuzzy_control')


def fuzzy_server_soak_10min():
    """FuzzyServer's RSS growth over ten minutes of control (600 simulated s at 10x real time, 100 Hz, a goal
    switch every 5 simulated s), measured, not extrapolated."""

    return servo_bench.run_soak('fuzzycontrol.launch', '/FuzzyServer')


# (name, function) pairs for bench.BENCHES; each function's first docstring line is its description.
BENCHES = [(f.__name__, f) for f in (fuzzy_inference, fuzzy_against_fuzzylite, fuzzy_code_generation,
                                     fuzzy_eight_per_tick, fuzzy_memory, fuzzy_goal_switch_latency,
                                     fuzzy_server_loop_100hz, fuzzy_server_soak_10min)]
IN_PROCESS = BENCHES[:5]   # need no ROS master: `python -m tutorial_controller.lab.fuzzy_bench` runs these


if __name__ == '__main__':
    import json
    print(json.dumps({name: bench() for name, bench in IN_PROCESS}, indent=2))
