"""Reads fuzzylite's FLL (what QtFuzzyLite saves) into a ``FuzzyDefinition`` (pure, no rospy).

``read_fll(text, source)`` / ``load_fll(path)`` return the same definition type as the YAML loader:

* a file within the YAML format's reach (one rule block of complete ``if e is A and ce is B then out is C``
  rows, Triangle/Trapezoid terms, Minimum or AlgebraicProduct conjunction, Minimum implication, Maximum
  aggregation, Centroid, a finite default, no hedges or weights, the same lock-range on every input) gives
  the *classic* definition, identical to the YAML one (``to_fll`` then ``read_fll`` round-trips every
  shipped YAML), evaluated by the compiled fast path and expressible in scikit-fuzzy;
* anything else fuzzylite 6.0 defines and ``engine`` implements gives a *general* definition
  (``definition.engine``), evaluated by ``engine.GeneralController``.

The incremental law's defaults (gain, limits) are not part of FLL: ``to_fll`` writes them into the engine's
description (``description: law: gain G limits LOW HIGH``), which QtFuzzyLite keeps; a file without them
gets the YAML format's defaults (gain 1, no limits).

Anything not supported is refused with one ValueError naming the feature and the file line
(``servo.fll:12: ...``); nothing is half-loaded.
"""
import math
import re

from tutorial_controller.fuzzy.definition import FuzzyDefinition
from tutorial_controller.fuzzy.engine import EngineError, build_engine

_SECTIONS = {'Engine', 'InputVariable', 'OutputVariable', 'RuleBlock'}
_KEYS = {
    'Engine': {'description'},
    'InputVariable': {'description', 'enabled', 'range', 'lock-range', 'term'},
    'OutputVariable': {'description', 'enabled', 'range', 'lock-range', 'term', 'aggregation', 'defuzzifier',
                       'default', 'lock-previous'},
    'RuleBlock': {'description', 'enabled', 'conjunction', 'disjunction', 'implication', 'activation', 'rule'},
}
_RENAMED = {'accumulation': 'aggregation (fuzzylite 5 name; save the file with QtFuzzyLite 6)',
            'lock-valid': 'lock-previous (fuzzylite 5 name)'}
_LAW = re.compile(r'law:\s*gain\s+(?P<gain>\S+)(?:\s+limits\s+(?P<low>\S+)\s+(?P<high>\S+))?')


def load_fll(path):
    with open(path) as stream:
        text = stream.read()
    return read_fll(text, source=path)


def read_fll(text, source='<fll>', classic=True):
    """The FuzzyDefinition of the FLL ``text``; ValueError 'source:line: reason' on anything unsupported.
    ``classic=False`` keeps even a YAML-expressible file on the general engine (the bench compares them)."""
    spec, lines = _parse(text, source)
    try:
        engine = build_engine(spec)
    except EngineError as error:
        raise ValueError('%s:%s: %s' % (source, _line_of(error.where, lines), error))
    law, law_line = _law(spec.get('description', ''), source, lines)
    classic = _as_classic(spec, engine, law) if classic else None
    if classic is not None:
        try:
            return FuzzyDefinition.from_dict(classic)
        except ValueError:
            pass   # e.g. contradicting rows, which fuzzylite allows: the general engine takes it
    return FuzzyDefinition.from_engine(spec, law)


def _line_of(where, lines):
    for length in range(len(where), -1, -1):
        if where[:length] in lines:
            return lines[where[:length]]
    return 1


def _fail(source, number, message):
    raise ValueError('%s:%d: %s' % (source, number, message))


def _boolean(value, source, number, key):
    if value not in ('true', 'false'):
        _fail(source, number, '%s must be true or false, got %r' % (key, value))
    return value == 'true'


def _scalar(value, source, number, key):
    try:
        return float(value)   # accepts nan, inf, -inf as fuzzylite does
    except ValueError:
        _fail(source, number, '%s: expected a number, got %r' % (key, value))


def _operator(value):
    return None if value in ('none', '') else value


def _parse(text, source):
    """FLL text -> (engine description dict, {item path: line number})."""
    spec = {'name': '', 'description': '', 'inputs': [], 'outputs': [], 'rule_blocks': []}
    lines = {}
    current, kind, path = None, None, ()
    for number, raw_line in enumerate(text.splitlines(), 1):
        line = raw_line.split('#', 1)[0].strip()
        if not line:
            continue
        key, separator, value = line.partition(':')
        key, value = key.strip(), value.strip()
        if not separator:
            _fail(source, number, 'expected "key: value", got %r' % line)
        if key in _SECTIONS:
            kind = key
            if key == 'Engine':
                if current is not None:
                    _fail(source, number, 'Engine: must come first and once')
                spec['name'] = value or 'fuzzy'
                current, path = spec, ()
            else:
                if current is None:
                    _fail(source, number, 'the file must start with "Engine: name"')
                collection = {'InputVariable': 'inputs', 'OutputVariable': 'outputs', 'RuleBlock': 'rule_blocks'}[key]
                if key == 'RuleBlock':
                    current = {'name': value, 'enabled': True, 'conjunction': None, 'disjunction': None,
                               'implication': None, 'activation': 'General', 'rules': []}
                else:
                    current = {'name': value, 'enabled': True, 'range': [0.0, 1.0], 'lock_range': False,
                               'terms': []}
                    if key == 'OutputVariable':
                        current.update(aggregation=None, defuzzifier=None, default=math.nan, lock_previous=False)
                path = (collection, len(spec[collection]))
                spec[collection].append(current)
            lines[path] = number
            continue
        if current is None:
            _fail(source, number, 'the file must start with "Engine: name", got %r' % line)
        if key in _RENAMED:
            _fail(source, number, '%r is not supported: use %s' % (key, _RENAMED[key]))
        if key not in _KEYS[kind]:
            _fail(source, number, '%s: unknown key %r (known: %s)' % (kind, key, ', '.join(sorted(_KEYS[kind]))))
        item = path + (key.replace('-', '_'),)
        if key == 'description':
            current['description'] = value
        elif key == 'enabled':
            current['enabled'] = _boolean(value, source, number, key)
        elif key == 'lock-range':
            current['lock_range'] = _boolean(value, source, number, key)
        elif key == 'lock-previous':
            current['lock_previous'] = _boolean(value, source, number, key)
        elif key == 'range':
            parts = value.split()
            if len(parts) != 2:
                _fail(source, number, 'range: expected "low high", got %r' % value)
            current['range'] = [_scalar(p, source, number, key) for p in parts]
        elif key == 'default':
            current['default'] = _scalar(value, source, number, key)
        elif key == 'term':
            parts = value.split(None, 2)
            if len(parts) < 2:
                _fail(source, number, 'term: expected "name Class parameters", got %r' % value)
            item = path + ('terms', len(current['terms']))
            current['terms'].append([parts[0], parts[1], parts[2] if len(parts) > 2 else ''])
        elif key == 'defuzzifier':
            parts = value.split()
            current['defuzzifier'] = None if not parts or parts[0] == 'none' else [
                parts[0], ' '.join(parts[1:])]
        elif key in ('aggregation', 'conjunction', 'disjunction', 'implication', 'activation'):
            current[key] = _operator(value)
        elif key == 'rule':
            item = path + ('rules', len(current['rules']))
            current['rules'].append(value)
        lines[item] = number
    if current is None:
        _fail(source, 1, 'empty file: expected "Engine: name"')
    return spec, lines


def _law(description, source, lines):
    match = _LAW.search(description or '')
    if not match:
        return {}, None
    number = lines.get(('description',), 1)
    law = {'gain': _scalar(match.group('gain'), source, number, 'law gain')}
    if match.group('low') is not None:
        law['limits'] = [_scalar(match.group(k), source, number, 'law limits') for k in ('low', 'high')]
    return law, number


_CLASSIC_SHAPES = {'Triangle': 'triangle', 'Trapezoid': 'trapezoid'}
_CLASSIC_AND = {'Minimum': 'min', 'AlgebraicProduct': 'product'}


def _as_classic(spec, engine, law):
    """The YAML-format dict of the engine when that format expresses it exactly, else None."""
    if len(engine.outputs) != 1 or len(engine.blocks) != 1:
        return None
    output, block = engine.outputs[0], engine.blocks[0]
    variables = engine.inputs + [output]
    if not all(v.enabled for v in variables) or not block.enabled:
        return None
    locks = {v.lock_range for v in engine.inputs}
    if len(locks) != 1 or output.lock_range or output.lock_previous or not math.isfinite(output.default):
        return None
    if output.aggregation != 'Maximum' or output.defuzzifier[0] != 'Centroid' or block.implication != 'Minimum':
        return None
    conjunction = _CLASSIC_AND.get(block.conjunction, 'min' if len(engine.inputs) == 1 else None)
    if conjunction is None:
        return None
    rows = []
    for rule in block.rules:
        row = _classic_row(rule, len(engine.inputs))
        if row is None:
            return None
        rows.append(row)
    dict_variables = []
    for variable, role in zip(variables, ['input'] * len(engine.inputs) + ['output']):
        terms = {}
        for name, term in variable.terms.items():
            if term.kind not in _CLASSIC_SHAPES or term.height != 1.0:
                return None
            terms[name] = [_CLASSIC_SHAPES[term.kind]] + list(term.params)
        dict_variables.append({'name': variable.name, 'range': [variable.low, variable.high], 'terms': terms})
    dict_variables[-1]['default'] = output.default
    return {'name': engine.name, 'inputs': dict_variables[:-1], 'output': dict_variables[-1], 'rules': rows,
            'and': conjunction, 'implication': 'min', 'aggregation': 'max', 'defuzzifier': 'centroid',
            'resolution': output.defuzzifier[1], 'out_of_range': 'clamp' if locks.pop() else 'zero', 'law': law}


def _classic_row(rule, input_count):
    """[term per input in order..., output term] for 'if a is A and b is B ... then out is C', else None."""
    from tutorial_controller.fuzzy.engine import Proposition
    if rule.weight != 1.0 or len(rule.conclusions) != 1 or rule.conclusions[0].hedges:
        return None
    propositions = []
    node = rule.antecedent
    while not isinstance(node, Proposition):
        if node[0] != 'and' or not isinstance(node[2], Proposition):
            return None
        propositions.append(node[2])
        node = node[1]
    propositions.append(node)
    propositions.reverse()
    if len(propositions) != input_count:
        return None
    for index, proposition in enumerate(propositions):
        if proposition.output or proposition.index != index or proposition.hedges:
            return None
    return [p.term for p in propositions] + [rule.conclusions[0].term]
