"""The differential test: random valid engines (fll_generator) evaluated by the package and by the
fuzzylite 6.0 program on the same points (every breakpoint, next to each, beyond the ranges), in order
through one engine. Every output must agree (NaN with NaN, inf with inf, else within 1e-6) and the
package must never raise; an engine of the fast path's shape is also evaluated there, bit-identical to
the general engine. A failure is shrunk by hypothesis to a minimal engine, written to
output/fuzz/failing.fll.

The budget: FUZZ_EXAMPLES engines (200 in the suite, ``make fuzz`` runs 10x), from a fixed seed.
"""
import os

from hypothesis import HealthCheck, given, seed, settings

from fll_generator import engine
from fll_points import points, same
from tutorial_controller.fuzzy import compile_definition, read_fll
from tutorial_controller.fuzzy.general_controller import GeneralController
from tutorial_controller.lab.fuzzylite_cli import run_fuzzylite_file

EXAMPLES = int(os.environ.get('FUZZ_EXAMPLES', '200'))
POINTS = 40
FAILING = os.path.join(os.path.dirname(__file__), '..', '..', 'output', 'fuzz', 'failing.fll')
COUNTS = {'engines': 0, 'fast path': 0, 'points': 0, 'outputs': 0, 'finite': 0}


def outputs(value):
    return value if isinstance(value, tuple) else (value,)


def disagreements(text, path):
    """(points, [(point, ours, theirs)]) for the engine ``text`` written at ``path``."""
    definition = read_fll(text)
    at = points(definition, POINTS, seed=len(text))
    theirs = run_fuzzylite_file(path, [v.name for v in definition.inputs], [v.name for v in definition.outputs], at)
    general = GeneralController(definition)
    fast = compile_definition(definition)
    wrong = []
    for point, row in zip(at, theirs):
        ours = outputs(general.evaluate(*point))
        if not fast.stateful:
            assert repr(outputs(fast.evaluate(*point))) == repr(ours), ('fast path', point)
        wrong += [(point, o, t) for o, t in zip(ours, row) if not same(o, t)]
        COUNTS['finite'] += sum(1 for t in row if t == t and abs(t) != float('inf'))
    COUNTS['engines'] += 1
    COUNTS['fast path'] += not fast.stateful
    COUNTS['points'] += len(at)
    COUNTS['outputs'] += len(at) * len(definition.outputs)
    return wrong


@seed(20261221)
@settings(max_examples=EXAMPLES, deadline=None, database=None, derandomize=False, print_blob=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(engine())
def test_random_engines_agree_with_fuzzylite(tmp_path_factory, generated):
    text, classic = generated
    path = str(tmp_path_factory.mktemp('fuzz') / 'engine.fll')
    with open(path, 'w') as stream:
        stream.write(text)
    try:
        wrong = disagreements(text, path)
    except BaseException:
        _keep(text)
        raise
    if wrong:
        _keep(text)
    assert not wrong, '%d outputs differ, e.g. %r\n%s' % (len(wrong), wrong[:3], text)


def _keep(text):
    os.makedirs(os.path.dirname(FAILING), exist_ok=True)
    with open(FAILING, 'w') as stream:   # the last one written is hypothesis's shrunk example
        stream.write(text)


def test_the_budget_was_run():
    """Runs after the property (file order): the counts it reached, printed for the record."""
    print('differential test: %(engines)d engines (%(fast path)d on the fast path), %(points)d points, '
          '%(outputs)d outputs compared with fuzzylite (%(finite)d finite)' % COUNTS)
    assert COUNTS['engines'] >= EXAMPLES and COUNTS['fast path'] >= EXAMPLES // 10
    assert COUNTS['finite'] >= COUNTS['outputs'] // 2, 'mostly NaN or inf: not a comparison'
