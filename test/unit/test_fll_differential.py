"""The differential test: random valid engines (fll_generator) evaluated by the package and by the
fuzzylite 6.0 program on the same points (every breakpoint, next to each, beyond the ranges), in order
through one engine. Every output must agree (NaN with NaN, inf with inf, else within 1e-6) and the
package must never raise; an engine of the fast path's shape is also evaluated there, bit-identical to
the general engine. FLL engines, and FIS and FCL files read by the package's readers and by the
program's own importers. A failure is shrunk by hypothesis to a minimal engine, written to
output/fuzz/failing.fll (.fis, .fcl).

The budget: FUZZ_EXAMPLES FLL engines (200 in the suite, ``make fuzz`` runs 10x) and as many FIS files
and FCL files, from a fixed seed; at the end, every term class (with a height too), norm in each role,
hedge, activation method, defuzzifier, fuzzylite 5 name and FIS and FCL keyword must have been drawn.
"""
import os
import re

from hypothesis import HealthCheck, given, seed, settings

from fll_generator import engine, foreign_engine
from fll_points import points, same
from tutorial_controller.fuzzy import compile_definition, load_definition, read_fll
from tutorial_controller.fuzzy.activation import ACTIVATIONS
from tutorial_controller.fuzzy.defuzzifiers import INTEGRAL_DEFUZZIFIERS, WEIGHTED_DEFUZZIFIERS
from tutorial_controller.fuzzy.formats.fcl_reader import DEFUZZIFIERS as FCL_DEFUZZIFIERS
from tutorial_controller.fuzzy.formats.fcl_reader import SNORMS as FCL_SNORMS
from tutorial_controller.fuzzy.formats.fcl_reader import TNORMS as FCL_TNORMS
from tutorial_controller.fuzzy.formats.fis_reader import CLASSES as FIS_CLASSES
from tutorial_controller.fuzzy.formats.fis_reader import DEFUZZIFIERS as FIS_DEFUZZIFIERS
from tutorial_controller.fuzzy.formats.fis_reader import HEDGE_CODES
from tutorial_controller.fuzzy.formats.fis_reader import SNORMS as FIS_SNORMS
from tutorial_controller.fuzzy.formats.fis_reader import TNORMS as FIS_TNORMS
from tutorial_controller.fuzzy.hedges import HEDGES
from tutorial_controller.fuzzy.norms import SNORMS, TNORMS
from tutorial_controller.fuzzy.terms import TERM_CLASSES
from tutorial_controller.fuzzy.general_controller import GeneralController
from tutorial_controller.lab.fuzzylite_cli import run_fuzzylite_file

EXAMPLES = int(os.environ.get('FUZZ_EXAMPLES', '200'))
POINTS = 40
FAILING = os.path.join(os.path.dirname(__file__), '..', '..', 'output', 'fuzz', 'failing.fll')
COUNTS = {'engines': 0, 'fast path': 0, 'points': 0, 'outputs': 0, 'finite': 0, 'fis': 0, 'fcl': 0}
SEEN = set()   # what the engines had: ('term', Triangle), ('fis hedge', 0.2), ...


def features(definition, text):
    """What ``definition`` (read from ``text``) has, as (kind, name) pairs."""
    engine = definition.engine
    found = {('fll name', key) for key in ('accumulation', 'lock-valid') if '  %s:' % key in text}
    found |= {('fll name', 'activation T-norm')} if re.search(r'activation: (%s)$' % '|'.join(TNORMS), text, re.M) \
        else set()
    for variable in engine.inputs + engine.outputs:
        for term in variable.terms.values():
            found.add(('term', term.kind))
            if term.height != 1.0:
                found.add(('term with a height', term.kind))
        if variable.is_output:
            found |= {('aggregation', variable.aggregation), ('defuzzifier', variable.defuzzifier[0])}
            if isinstance(variable.defuzzifier[1], str):
                found.add(('weighted type', variable.defuzzifier[1]))
    for block in engine.blocks:
        found |= {('conjunction', block.conjunction), ('disjunction', block.disjunction),
                  ('implication', block.implication), ('activation', block.activation.name)}
        for rule in block.rules:
            found |= {('hedge', h) for h in re.findall(r'\b(%s)\b' % '|'.join(HEDGES), rule.text)}
    return found


def foreign_features(file_format, text):
    """The FIS or FCL keywords of ``text``."""
    if file_format == 'fis':
        found = {('fis method', key, value) for key, value in re.findall(r"^(\w+Method)='(\w+)'", text, re.M)}
        found |= {('fis mf', kind) for kind in re.findall(r"^MF\d+='\w+':'(\w+)'", text, re.M)}
        for codes in re.findall(r'^([-\d. ]+),', text, re.M):
            found |= {('fis hedge', round(abs(float(c)) % 1.0, 2)) for c in codes.split()}
        return found
    found = {('fcl', key, value) for key, value in re.findall(r'^  (AND|OR|ACT|ACCU|METHOD) : (\w+);', text, re.M)}
    return found | {('fcl', flag) for flag, mark in (('NC', ' | NC;'), ('LOCK', 'LOCK :')) if mark in text}


def outputs(value):
    return value if isinstance(value, tuple) else (value,)


def disagreements(text, path, file_format='fll'):
    """(points, [(point, ours, theirs)]) for the engine ``text`` written at ``path``."""
    definition = read_fll(text) if file_format == 'fll' else load_definition(path)
    SEEN.update(features(definition, text) if file_format == 'fll' else foreign_features(file_format, text))
    at = points(definition, POINTS, seed=len(text))
    theirs = run_fuzzylite_file(path, [v.name for v in definition.inputs], [v.name for v in definition.outputs], at,
                                file_format=file_format)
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


@seed(20261222)
@settings(max_examples=EXAMPLES, deadline=None, database=None, derandomize=False, print_blob=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(foreign_engine('fis'))
def test_random_fis_files_agree_with_fuzzylite(tmp_path_factory, generated):
    foreign_file_agrees(tmp_path_factory, *generated)


@seed(20261223)
@settings(max_examples=EXAMPLES, deadline=None, database=None, derandomize=False, print_blob=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(foreign_engine('fcl'))
def test_random_fcl_files_agree_with_fuzzylite(tmp_path_factory, generated):
    foreign_file_agrees(tmp_path_factory, *generated)


def foreign_file_agrees(tmp_path_factory, file_format, text):
    path = str(tmp_path_factory.mktemp('fuzz') / ('engine.' + file_format))
    with open(path, 'w') as stream:
        stream.write(text)
    try:
        wrong = disagreements(text, path, file_format)
    except BaseException:
        _keep(text, file_format)
        raise
    COUNTS[file_format] += 1
    if wrong:
        _keep(text, file_format)
    assert not wrong, '%d outputs differ, e.g. %r\n%s' % (len(wrong), wrong[:3], text)


def _keep(text, file_format='fll'):
    failing = os.path.splitext(FAILING)[0] + '.' + file_format
    os.makedirs(os.path.dirname(failing), exist_ok=True)
    with open(failing, 'w') as stream:   # the last one written is hypothesis's shrunk example
        stream.write(text)


def expected_features():
    """Everything the generator must have drawn in a full budget."""
    wanted = {('term', kind) for kind in TERM_CLASSES}
    wanted |= {('term with a height', kind) for kind in TERM_CLASSES if kind not in ('Constant', 'Linear', 'Function')}
    wanted |= {(role, norm) for role in ('conjunction', 'implication') for norm in TNORMS}
    wanted |= {('disjunction', norm) for norm in SNORMS} | {('aggregation', norm) for norm in SNORMS}
    wanted |= {('aggregation', None)} | {('hedge', h) for h in HEDGES} | {('activation', a) for a in ACTIVATIONS}
    wanted |= {('defuzzifier', d) for d in INTEGRAL_DEFUZZIFIERS + WEIGHTED_DEFUZZIFIERS}
    wanted |= {('weighted type', t) for t in ('Automatic', 'TakagiSugeno', 'Tsukamoto')}
    wanted |= {('fll name', n) for n in ('accumulation', 'lock-valid', 'activation T-norm')}
    wanted |= {('fis method', key, code) for key, table in (('AndMethod', FIS_TNORMS), ('ImpMethod', FIS_TNORMS),
                                                           ('OrMethod', FIS_SNORMS), ('AggMethod', FIS_SNORMS),
                                                           ('DefuzzMethod', FIS_DEFUZZIFIERS)) for code in table}
    wanted |= {('fis mf', kind) for kind in FIS_CLASSES} | {('fis hedge', code) for code, _ in HEDGE_CODES}
    wanted |= {('fcl', key, code) for key, table in (('AND', FCL_TNORMS), ('ACT', FCL_TNORMS), ('OR', FCL_SNORMS),
                                                    ('ACCU', FCL_SNORMS), ('METHOD', FCL_DEFUZZIFIERS))
               for code in table if code != 'NONE' or key != 'METHOD'}
    return wanted | {('fcl', 'NC'), ('fcl', 'LOCK')}


def test_the_budget_was_run():
    """Runs after the properties (file order): the counts they reached, printed for the record, and what
    the generator drew."""
    print('differential test: %(engines)d engines (%(fast path)d on the fast path; %(fis)d FIS and %(fcl)d FCL '
          'files), %(points)d points, %(outputs)d outputs compared with fuzzylite (%(finite)d finite)' % COUNTS)
    assert COUNTS['engines'] >= 3 * EXAMPLES and COUNTS['fast path'] >= EXAMPLES // 10
    assert COUNTS['finite'] >= COUNTS['outputs'] // 2, 'mostly NaN or inf: not a comparison'
    if EXAMPLES >= 200:
        missing = sorted(expected_features() - SEEN, key=repr)
        assert not missing, 'never drawn: %r' % missing
