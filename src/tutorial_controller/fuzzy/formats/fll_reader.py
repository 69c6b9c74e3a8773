"""The FLL reader (fuzzylite's format, what QtFuzzyLite saves): ``read_fll``/``load_fll`` (pure, no rospy).

The reader takes every key fuzzylite 6.0 reads, fuzzylite 5's names as fuzzylite 6.0 takes them
(``accumulation`` is the aggregation, ``lock-valid`` lock-previous, a T-norm as ``activation`` the
implication; each named in ``definition.notes``); anything the model refuses, or a key fuzzylite does not
know, raises one ValueError naming the file line (``servo.fll:12: ...``); nothing is half-loaded. The
incremental law's defaults (gain, limits) are not FLL: the engine's description carries them
(``description: law: gain G limits LOW HIGH``), which QtFuzzyLite keeps; without it a file gets gain 1
and no limits. The writer is ``fll_writer.to_fll``.
"""
import re

from tutorial_controller.fuzzy.formats.common import definition_at_lines, new_block, new_variable
from tutorial_controller.fuzzy.norms import TNORMS

_SECTIONS = {'Engine', 'InputVariable', 'OutputVariable', 'RuleBlock'}
_KEYS = {
    'Engine': {'description'},
    'InputVariable': {'description', 'enabled', 'range', 'lock-range', 'term'},
    'OutputVariable': {'description', 'enabled', 'range', 'lock-range', 'term', 'aggregation', 'defuzzifier',
                       'default', 'lock-previous'},
    'RuleBlock': {'description', 'enabled', 'conjunction', 'disjunction', 'implication', 'activation', 'rule'},
}
_RENAMED = {'accumulation': 'aggregation', 'lock-valid': 'lock-previous'}   # fuzzylite 5's names, 6.0 reads them
_LAW = re.compile(r'law:\s*gain\s+(?P<gain>\S+)(?:\s+limits\s+(?P<low>\S+)\s+(?P<high>\S+))?')


def load_fll(path):
    with open(path) as stream:
        text = stream.read()
    return read_fll(text, source=path)


def read_fll(text, source='<fll>'):
    """The FuzzyDefinition of the FLL ``text``; ValueError 'source:line: reason' on anything unsupported."""
    notes = []
    spec, lines = parse_fll(text, source, notes)
    definition = definition_at_lines(spec, lines, source, law_of(spec.get('description', ''), source,
                                                                lines.get(('description',), 1)))
    definition.notes = notes
    return definition


def _fail(source, number, message):
    raise ValueError('%s:%d: %s' % (source, number, message))


def _boolean(value, source, number, key):
    if value not in ('true', 'false'):
        _fail(source, number, '%s must be true or false, got %r' % (key, value))
    return value == 'true'


def scalar(value, source, number, key):
    """A number as fuzzylite reads one (nan, inf and -inf included)."""
    try:
        return float(value)
    except ValueError:
        _fail(source, number, '%s: expected a number, got %r' % (key, value))


def _operator(value):
    return None if value in ('none', '') else value


def parse_fll(text, source, notes=None):
    """FLL text -> (engine description dict, {item path: line number}); what fuzzylite 5 named otherwise is
    read as fuzzylite 6.0 reads it and told in ``notes`` ('source:line: ...')."""
    notes = [] if notes is None else notes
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
                    current = new_block(value)
                else:
                    current = new_variable(value, key == 'OutputVariable', len(spec['inputs']) + len(spec['outputs']))
                path = (collection, len(spec[collection]))
                spec[collection].append(current)
            lines[path] = number
            continue
        if current is None:
            _fail(source, number, 'the file must start with "Engine: name", got %r' % line)
        if key in _RENAMED and kind == 'OutputVariable':
            notes.append('%s:%d: %s is fuzzylite 5\'s name: read as %s' % (source, number, key, _RENAMED[key]))
            key = _RENAMED[key]
        if key == 'activation' and value in TNORMS:   # fuzzylite 4/5's activation is 6.0's implication
            notes.append('%s:%d: activation %s is a T-norm (fuzzylite 5): read as the implication'
                         % (source, number, value))
            key = 'implication'
        if key not in _KEYS[kind]:
            _fail(source, number, '%s: unknown key %r (known: %s)' % (kind, key, ', '.join(sorted(_KEYS[kind]))))
        item = path + (key.replace('-', '_'),)
        if key == 'description':
            current['description'] = value
        elif key in ('enabled', 'lock-range', 'lock-previous'):
            current[key.replace('-', '_')] = _boolean(value, source, number, key)
        elif key == 'range':
            parts = value.split()
            if len(parts) != 2:
                _fail(source, number, 'range: expected "low high", got %r' % value)
            current['range'] = [scalar(p, source, number, key) for p in parts]
        elif key == 'default':
            current['default'] = scalar(value, source, number, key)
        elif key == 'term':
            parts = value.split(None, 2)
            if len(parts) < 2:
                _fail(source, number, 'term: expected "name Class parameters", got %r' % value)
            item = path + ('terms', len(current['terms']))
            current['terms'].append([parts[0], parts[1], parts[2] if len(parts) > 2 else ''])
        elif key == 'defuzzifier':
            parts = value.split()
            current['defuzzifier'] = None if not parts or parts[0] == 'none' else [parts[0], ' '.join(parts[1:])]
        elif key in ('aggregation', 'conjunction', 'disjunction', 'implication', 'activation'):
            current[key] = _operator(value)
        elif key == 'rule':
            item = path + ('rules', len(current['rules']))
            current['rules'].append(value)
        lines[item] = number
    if current is None:
        _fail(source, 1, 'empty file: expected "Engine: name"')
    return spec, lines


def law_of(description, source, number):
    match = _LAW.search(description or '')
    if not match:
        return {}
    law = {'gain': scalar(match.group('gain'), source, number, 'law gain')}
    if match.group('low') is not None:
        law['limits'] = [scalar(match.group(k), source, number, 'law limits') for k in ('low', 'high')]
    return law
