"""The YAML reader: the package's own format (config/fuzzy/servo.yaml), read into the engine model (pure,
no rospy); the writer is ``yaml_writer.to_yaml``::

    name: servo                     # free text (spaces become _), used in the FLL export and in messages
    inputs:                         # one or more, in the order the rules and evaluate() take them
      - name: e
        range: [-7, 7]
        terms: {N: [trapezoid, -7, -7, -1.75, 0], Z: [triangle, -1.75, 0, 1.75], ...}
    output:                         # exactly one
      name: out
      range: [-3.5, 3.5]
      default: 0                    # the output when no rule fires
      terms: {NB: [triangle, -3.5, -3.5, -1.75], ...}
    rules:                          # rows: one term per input, then the output term
      - [N, N, NB]
    and: min                        # min | product (conjunction of the antecedents)
    implication: min                # min
    aggregation: max                # max
    defuzzifier: centroid           # centroid
    resolution: 200                 # output samples of the centroid (fuzzylite's cell midpoints)
    out_of_range: zero              # zero | clamp: an input outside its range fires nothing (fuzzylite) or is
                                    # clamped to the range (lock-range)
    law: {gain: 0.0111111, limits: [-3.14159265, 3.14159265]}   # optional: defaults of the incremental law

Shapes are ``[triangle, a, b, c]`` and ``[trapezoid, a, b, c, d]`` (fuzzylite's Triangle and Trapezoid);
their vertices must lie within the variable's range. Names are identifiers. Rows that give one
antecedent two consequents are refused. The engine is Mamdani: one rule block, Maximum aggregation,
Minimum implication, Centroid: the compiled fast path takes every YAML definition.
"""
import math
import re

from tutorial_controller.fuzzy.definition import OUT_OF_RANGE_MODES, FuzzyDefinition
from tutorial_controller.fuzzy.formats.fll_writer import law_description
from tutorial_controller.fuzzy.model import RESERVED

AND_OPERATORS = {'min': 'Minimum', 'product': 'AlgebraicProduct'}
SHAPES = {'triangle': ('Triangle', 3), 'trapezoid': ('Trapezoid', 4)}
_NAME = re.compile(r'^[A-Za-z_][A-Za-z0-9_]*$')
_FIXED_CHOICES = {'implication': ('min',), 'aggregation': ('max',), 'defuzzifier': ('centroid',)}
_KNOWN = {'name', 'description', 'inputs', 'output', 'rules', 'and', 'implication', 'aggregation', 'defuzzifier',
          'resolution', 'out_of_range', 'law'}


def load_yaml(path):
    """Reads and validates a YAML definition file; ValueError naming the file."""
    import yaml
    with open(path) as stream:
        data = yaml.safe_load(stream)
    try:
        return definition_from_dict(data)
    except ValueError as error:
        raise ValueError('%s: %s' % (path, error))


def definition_from_dict(data):
    """The FuzzyDefinition of a parsed YAML mapping; ValueError saying what is wrong."""
    if not isinstance(data, dict):
        raise ValueError('a fuzzy definition is a mapping, got %r' % type(data).__name__)
    unknown = sorted(set(data) - _KNOWN)
    if unknown:
        raise ValueError('unknown keys %s (known: %s)' % (unknown, ', '.join(sorted(_KNOWN))))
    inputs, output, rows = data.get('inputs'), data.get('output'), data.get('rules')
    if not isinstance(inputs, list) or not inputs:
        raise ValueError('inputs: expected a non-empty list of variables')
    if not isinstance(output, dict):
        raise ValueError('output: expected one variable (a mapping)')
    if not isinstance(rows, list) or not rows:
        raise ValueError('rules: expected a non-empty list of rows')
    conjunction = data.get('and', 'min')
    if conjunction not in AND_OPERATORS:
        raise ValueError('and: must be one of %s, got %r' % (', '.join(AND_OPERATORS), conjunction))
    for key, choices in _FIXED_CHOICES.items():
        if data.get(key, choices[0]) not in choices:
            raise ValueError('%s: must be one of %s, got %r' % (key, ', '.join(choices), data[key]))
    mode = data.get('out_of_range', 'zero')
    if mode not in OUT_OF_RANGE_MODES:
        raise ValueError('out_of_range: must be one of %s, got %r' % (', '.join(OUT_OF_RANGE_MODES), mode))
    resolution = data.get('resolution', 200)
    if isinstance(resolution, bool) or not isinstance(resolution, int) or resolution < 2:
        raise ValueError('resolution: must be an integer >= 2, got %r' % (resolution,))
    law = data.get('law') or {}
    if not isinstance(law, dict) or set(law) - {'gain', 'limits'}:
        raise ValueError('law: expected a mapping with gain and/or limits, got %r' % (law,))
    law = dict(law)
    if 'gain' in law:
        law['gain'] = _finite(law['gain'], 'law.gain')
    if 'limits' in law:
        law['limits'] = list(_ordered_pair(law['limits'], 'law.limits'))
    variables = [_variable(v, 'input', False) for v in inputs] + [_variable(output, 'output', True)]
    spec_inputs = [dict(v, lock_range=mode == 'clamp') for v in variables[:-1]]
    spec_output = dict(variables[-1], lock_range=False, aggregation='Maximum',
                       defuzzifier=['Centroid', str(resolution)], lock_previous=False)
    rules = _rules(rows, variables)
    name = str(data.get('name', 'fuzzy')).replace(' ', '_') or 'fuzzy'
    spec = {'name': name, 'description': law_description(law), 'inputs': spec_inputs, 'outputs': [spec_output],
            'rule_blocks': [{'name': 'rules', 'enabled': True, 'conjunction': AND_OPERATORS[conjunction],
                             'disjunction': 'Maximum', 'implication': 'Minimum', 'activation': 'General',
                             'rules': rules}]}
    return FuzzyDefinition(spec, law)


def _finite(value, where):
    if isinstance(value, bool):
        raise ValueError('%s: expected a number, got %r' % (where, value))
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError('%s: expected a number, got %r' % (where, value))
    if not math.isfinite(number):
        raise ValueError('%s: must be finite, got %r' % (where, value))
    return number


def _ordered_pair(value, where):
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise ValueError('%s: expected [low, high], got %r' % (where, value))
    low, high = _finite(value[0], where), _finite(value[1], where)
    if low >= high:
        raise ValueError('%s: expected low < high, got %r' % (where, value))
    return low, high


def _identifier(name, where):
    name = str(name)
    if not _NAME.match(name) or name.lower() in RESERVED or name in RESERVED:
        raise ValueError('%s name %r: must be an identifier (letters, digits, _) and not a rule keyword or '
                         'hedge' % (where, name))
    return name


def _variable(data, role, with_default):
    if not isinstance(data, dict) or 'name' not in data:
        raise ValueError('%s: expected a mapping with name, range and terms, got %r' % (role, data))
    name = _identifier(data['name'], role)
    where = '%s %r' % (role, name)
    allowed = {'name', 'range', 'terms'} | ({'default'} if with_default else set())
    if set(data) - allowed:
        raise ValueError('%s: unknown keys %s' % (where, sorted(set(data) - allowed)))
    low, high = _ordered_pair(data.get('range'), where + ' range')
    terms = data.get('terms')
    if not isinstance(terms, dict) or not terms:
        raise ValueError('%s: terms must be a non-empty mapping name -> [shape, vertices...]' % where)
    spec_terms = []
    for term_name, shape in terms.items():
        term_name = _identifier(term_name, where + ' term')
        if not isinstance(shape, (list, tuple)) or not shape or shape[0] not in SHAPES:
            raise ValueError('%s term %r: expected [%s, vertices...], got %r'
                             % (where, term_name, '|'.join(sorted(SHAPES)), shape))
        kind, count = SHAPES[shape[0]]
        vertices = list(shape[1:])
        if len(vertices) != count:
            raise ValueError('%s term %r: a %s takes %d vertices, got %d' % (where, term_name, shape[0], count,
                                                                            len(vertices)))
        vertices = [_finite(v, '%s term %r vertices' % (where, term_name)) for v in vertices]
        if any(later < earlier for earlier, later in zip(vertices, vertices[1:])):
            raise ValueError('%s term %r: vertices must be non-decreasing, got %r' % (where, term_name, shape[1:]))
        if vertices[0] == vertices[-1]:
            raise ValueError('%s term %r: zero-width support %r' % (where, term_name, shape[1:]))
        if vertices[0] < low or vertices[-1] > high:
            raise ValueError('%s term %r: vertices %r leave the range [%g, %g]' % (where, term_name, vertices,
                                                                                  low, high))
        spec_terms.append([term_name, kind, ' '.join(repr(v) for v in vertices)])
    variable = {'name': name, 'enabled': True, 'range': [low, high], 'terms': spec_terms}
    if with_default:
        variable['default'] = _finite(data.get('default', 0.0), where + ' default')
    return variable


def _rules(rows, variables):
    """Rule rows -> FLL rule texts; a row contradicting an earlier one is refused."""
    inputs, output = variables[:-1], variables[-1]
    seen, texts = {}, []
    for number, row in enumerate(rows, 1):
        if not isinstance(row, (list, tuple)) or len(row) != len(variables):
            raise ValueError('rule %d: expected [%s, %s], got %r' % (
                number, ', '.join(v['name'] for v in inputs), output['name'], row))
        row = [str(term) for term in row]
        for variable, term in zip(variables, row):
            names = [t[0] for t in variable['terms']]
            if term not in names:
                raise ValueError('rule %d: %s has no term %r (terms: %s)' % (number, variable['name'], term,
                                                                           ', '.join(names)))
        antecedent = tuple(row[:-1])
        if antecedent in seen and seen[antecedent][0] != row[-1]:
            raise ValueError('rule %d: %r contradicts rule %d' % (number, row, seen[antecedent][1]))
        seen.setdefault(antecedent, (row[-1], number))
        conditions = ' and '.join('%s is %s' % (v['name'], term) for v, term in zip(inputs, row))
        texts.append('if %s then %s is %s' % (conditions, output['name'], row[-1]))
    return texts
