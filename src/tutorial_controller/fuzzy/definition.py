"""A fuzzy controller definition: read from YAML, validated, and built as a scikit-fuzzy ControlSystem.

The YAML (see config/fuzzy/servo.yaml) is the contract every fuzzy controller in the package uses::

    name: servo                     # free text, used in the FLL export and in messages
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
    implication: min                # min (the only one scikit-fuzzy's Mamdani has)
    aggregation: max                # max
    defuzzifier: centroid           # centroid
    resolution: 200                 # output samples of the centroid (fuzzylite's default and the original's)
    out_of_range: zero              # zero | clamp: an input outside its range fires nothing (fuzzylite) or is
                                    # clamped to the range (scikit-fuzzy)
    law: {gain: 0.0111111, limits: [-3.14159265, 3.14159265]}   # optional: defaults of the incremental law

Shapes are ``[triangle, a, b, c]`` and ``[trapezoid, a, b, c, d]``; their vertices must lie within the
variable's range (so each out-of-range mode means the same in every evaluator, fuzzylite included).
Variable and term names are identifiers (they go verbatim into FLL rules).

API: ``files.load_definition(path)`` (YAML, or a QtFuzzyLite/fuzzylite ``.fll`` file through ``fll_reader``;
``package_definition_path('servo')`` finds the package's files) or
``FuzzyDefinition.from_dict(d)``; ``definition.with_out_of_range(mode)``;
``definition.digest`` (hash of the canonical content, the compile cache key); ``build_skfuzzy(definition)``.
Evaluate with ``tutorial_controller.fuzzy.compiled.compile_definition(definition)``.
"""
import hashlib
import json
import math
import re

from tutorial_controller.fuzzy.membership import parse_shape

OUT_OF_RANGE_MODES = ('zero', 'clamp')
AND_OPERATORS = ('min', 'product')
# Names go verbatim into FLL rules ("if e is N and ..."): identifiers, not fuzzylite's rule keywords or hedges.
_NAME = re.compile(r'^[A-Za-z_][A-Za-z0-9_]*$')
_RESERVED = {'if', 'is', 'and', 'or', 'then', 'with', 'not', 'any', 'very', 'somewhat', 'seldom', 'extremely'}
_FIXED_CHOICES = {'implication': ('min',), 'aggregation': ('max',), 'defuzzifier': ('centroid',)}


class Variable(object):
    """An input or output: name, [low, high] range and its terms (name -> Shape, in YAML order)."""

    def __init__(self, name, low, high, terms):
        self.name, self.low, self.high, self.terms = name, low, high, terms

    @property
    def term_names(self):
        return list(self.terms)


class FuzzyDefinition(object):
    """A validated fuzzy controller. Immutable by convention.

    *Classic* (the YAML format: Mamdani, N inputs, one output): ``inputs``, ``output``, ``rules``,
    ``and_operator``, ``resolution``, ``out_of_range``; compiled to the fast path, expressible in
    scikit-fuzzy. *General* (``is_general``; from an FLL file beyond the YAML format, see ``fll_reader``):
    ``engine`` (an ``engine.Engine``), ``inputs``, ``outputs`` (``output`` is the first), evaluated by
    ``engine.GeneralController``. Both have ``name``, ``default``, ``law_gain``, ``law_limits``, ``digest``.
    """

    def __init__(self, raw):
        self._raw = raw   # the normalised dict it was built from (to_dict, digest, with_out_of_range)
        self.name = raw['name']
        self.law_gain = float(raw['law'].get('gain', 1.0))
        self.law_limits = tuple(float(v) for v in raw['law'].get('limits', (-math.inf, math.inf)))
        self.is_general = 'engine' in raw
        if self.is_general:
            self.digest = hashlib.sha256(json.dumps(raw, sort_keys=True).encode()).hexdigest()
            from tutorial_controller.fuzzy.engine import build_engine
            self.engine = build_engine(raw['engine'])
            self.inputs, self.outputs = self.engine.inputs, self.engine.outputs
            self.output = self.outputs[0]
            self.default = self.output.default
            locks = {v.lock_range for v in self.inputs}
            self.out_of_range = ('clamp' if locks == {True} else 'zero') if len(locks) == 1 else 'per input'
            self.and_operator = self.resolution = self.rules = None
            return
        self.engine = None
        self.inputs = [_parse_variable(v, 'input', with_default=False) for v in raw['inputs']]
        self.output = _parse_variable(raw['output'], 'output', with_default=True)
        self.outputs = [self.output]
        self.default = float(raw['output'].get('default', 0.0))
        self.and_operator = raw['and']
        self.resolution = raw['resolution']
        self.out_of_range = raw['out_of_range']
        self.rules = _parse_rules(raw['rules'], self.inputs, self.output)
        self._raw = raw = _float_numbers(raw)   # 7 and 7.0 are the same definition (YAML vs FLL)
        self.digest = hashlib.sha256(json.dumps(raw, sort_keys=True).encode()).hexdigest()

    @classmethod
    def from_dict(cls, data):
        """Validates ``data`` (the parsed YAML); raises ValueError saying what is wrong."""
        return cls(_normalise(data))

    @classmethod
    def from_engine(cls, spec, law=None):
        """A general definition from an engine description (``fll_reader``'s); ValueError if invalid."""
        law = dict(law or {})
        if set(law) - {'gain', 'limits'}:
            raise ValueError('law: expected gain and/or limits, got %r' % (law,))
        raw = json.loads(json.dumps({'name': str(spec.get('name') or 'fuzzy'), 'engine': spec, 'law': law}))
        return cls(raw)

    def to_dict(self):
        return json.loads(json.dumps(self._raw))

    def with_out_of_range(self, mode):
        """The same controller with another out-of-range mode (the servers' ~out_of_range param); on a
        general definition: every input's lock-range (clamp: true, zero: false)."""
        if mode not in OUT_OF_RANGE_MODES:
            raise ValueError('out_of_range: must be one of %s, got %r' % (', '.join(OUT_OF_RANGE_MODES), mode))
        raw = self.to_dict()
        if self.is_general:
            for variable in raw['engine']['inputs']:
                variable['lock_range'] = mode == 'clamp'
            return FuzzyDefinition(raw)
        raw['out_of_range'] = mode
        return FuzzyDefinition.from_dict(raw)

    def __repr__(self):
        if self.is_general:
            return 'FuzzyDefinition(%r, general: %d inputs, %d outputs, %d rules)' % (
                self.name, len(self.inputs), len(self.outputs), sum(len(b.rules) for b in self.engine.blocks))
        return 'FuzzyDefinition(%r, %d inputs, %d rules, out_of_range=%s)' % (
            self.name, len(self.inputs), len(self.rules), self.out_of_range)


def package_definition_path(name='servo'):
    """Path of config/fuzzy/<name>.yaml in this package."""
    from tutorial_controller.resources import package_file
    return package_file('config', 'fuzzy', name + '.yaml')


def load_yaml_definition(path):
    """Reads and validates a YAML definition file (``files.load_definition`` takes FLL files too)."""
    import yaml
    with open(path) as stream:
        data = yaml.safe_load(stream)
    try:
        return FuzzyDefinition.from_dict(data)
    except ValueError as error:
        raise ValueError('%s: %s' % (path, error))


def _normalise(data):
    if not isinstance(data, dict):
        raise ValueError('a fuzzy definition is a mapping, got %r' % type(data).__name__)
    known = {'name', 'description', 'inputs', 'output', 'rules', 'and', 'implication', 'aggregation',
             'defuzzifier', 'resolution', 'out_of_range', 'law'}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ValueError('unknown keys %s (known: %s)' % (unknown, ', '.join(sorted(known))))
    raw = {
        'name': str(data.get('name', 'fuzzy')),
        'inputs': data.get('inputs'),
        'output': data.get('output'),
        'rules': data.get('rules'),
        'and': data.get('and', 'min'),
        'implication': data.get('implication', 'min'),
        'aggregation': data.get('aggregation', 'max'),
        'defuzzifier': data.get('defuzzifier', 'centroid'),
        'resolution': data.get('resolution', 200),
        'out_of_range': data.get('out_of_range', 'zero'),
        'law': data.get('law') or {},
    }
    if not isinstance(raw['inputs'], list) or not raw['inputs']:
        raise ValueError('inputs: expected a non-empty list of variables')
    if not isinstance(raw['output'], dict):
        raise ValueError('output: expected one variable (a mapping)')
    if not isinstance(raw['rules'], list) or not raw['rules']:
        raise ValueError('rules: expected a non-empty list of rows')
    if raw['and'] not in AND_OPERATORS:
        raise ValueError('and: must be one of %s, got %r' % (', '.join(AND_OPERATORS), raw['and']))
    for key, choices in _FIXED_CHOICES.items():
        if raw[key] not in choices:
            raise ValueError('%s: must be one of %s, got %r' % (key, ', '.join(choices), raw[key]))
    if raw['out_of_range'] not in OUT_OF_RANGE_MODES:
        raise ValueError('out_of_range: must be one of %s, got %r'
                         % (', '.join(OUT_OF_RANGE_MODES), raw['out_of_range']))
    resolution = raw['resolution']
    if isinstance(resolution, bool) or not isinstance(resolution, int) or resolution < 2:
        raise ValueError('resolution: must be an integer >= 2, got %r' % (resolution,))
    law = raw['law']
    if not isinstance(law, dict) or set(law) - {'gain', 'limits'}:
        raise ValueError('law: expected a mapping with gain and/or limits, got %r' % (law,))
    if 'gain' in law:
        _finite(law['gain'], 'law.gain')
    if 'limits' in law:
        _ordered_pair(law['limits'], 'law.limits')
    return json.loads(json.dumps(raw))   # a plain copy: YAML anchors and tuples flattened


def _float_numbers(raw):
    """A copy of a validated classic raw dict with every range, vertex, default and law number a float."""
    raw = json.loads(json.dumps(raw))
    for variable in raw['inputs'] + [raw['output']]:
        variable['range'] = [float(v) for v in variable['range']]
        variable['terms'] = {name: [spec[0]] + [float(v) for v in spec[1:]] for name, spec in variable['terms'].items()}
    raw['output']['default'] = float(raw['output'].get('default', 0.0))
    if 'gain' in raw['law']:
        raw['law']['gain'] = float(raw['law']['gain'])
    if 'limits' in raw['law']:
        raw['law']['limits'] = [float(v) for v in raw['law']['limits']]
    return raw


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
    if not _NAME.match(name) or name.lower() in _RESERVED:
        raise ValueError('%s name %r: must be an identifier (letters, digits, _) and not one of %s'
                         % (where, name, ', '.join(sorted(_RESERVED))))
    return name


def _parse_variable(data, role, with_default):
    if not isinstance(data, dict) or 'name' not in data:
        raise ValueError('%s: expected a mapping with name, range and terms, got %r' % (role, data))
    name = _identifier(data['name'], role)
    where = '%s %r' % (role, name)
    allowed = {'name', 'range', 'terms'} | ({'default'} if with_default else set())
    if set(data) - allowed:
        raise ValueError('%s: unknown keys %s' % (where, sorted(set(data) - allowed)))
    low, high = _ordered_pair(data.get('range'), where + ' range')
    if with_default:
        _finite(data.get('default', 0.0), where + ' default')
    terms = data.get('terms')
    if not isinstance(terms, dict) or not terms:
        raise ValueError('%s: terms must be a non-empty mapping name -> [shape, vertices...]' % where)
    shapes = {}
    for term_name, spec in terms.items():
        shape = parse_shape(_identifier(term_name, where + ' term'), spec, where)
        if shape.vertices[0] < low or shape.vertices[-1] > high:
            raise ValueError('%s term %r: vertices %r leave the range [%g, %g]'
                             % (where, term_name, list(shape.vertices), low, high))
        shapes[str(term_name)] = shape
    return Variable(name, low, high, shapes)


def _parse_rules(rows, inputs, output):
    """Rule rows -> list of (tuple of input term indices, output term index); conflicting rows rejected."""
    seen = {}
    rules = []
    for number, row in enumerate(rows, 1):
        if not isinstance(row, (list, tuple)) or len(row) != len(inputs) + 1:
            raise ValueError('rule %d: expected [%s, %s], got %r' % (
                number, ', '.join(v.name for v in inputs), output.name, row))
        indices = []
        for variable, term in zip(inputs + [output], row):
            names = variable.term_names
            if str(term) not in names:
                raise ValueError('rule %d: %s has no term %r (terms: %s)'
                                 % (number, variable.name, term, ', '.join(names)))
            indices.append(names.index(str(term)))
        antecedent, consequent = tuple(indices[:-1]), indices[-1]
        if antecedent in seen and seen[antecedent][0] != consequent:
            raise ValueError('rule %d: %r contradicts rule %d' % (number, row, seen[antecedent][1]))
        seen.setdefault(antecedent, (consequent, number))
        rules.append((antecedent, consequent))
    return rules


def build_skfuzzy(definition):
    """The definition as scikit-fuzzy objects: (ControlSystem, [Antecedent], Consequent).

    Classic definitions only: a general one (FLL beyond the YAML format) raises ValueError, as
    scikit-fuzzy's Mamdani ControlSystem cannot express it (docs/fuzzy.md lists what is beyond it).

    Universes are the range sampled at ``resolution + 1`` points plus every vertex, so skfuzzy's
    interpolated memberships are exact at the breakpoints. Use one ControlSystemSimulation per thread:
    the simulation keeps per-instance state, and a shared one mixes up inputs.
    """
    if definition.is_general:
        raise ValueError('%s: scikit-fuzzy cannot express this definition (general FLL engine)' % definition.name)
    import numpy as np
    import skfuzzy as fuzz
    from skfuzzy import control as ctrl

    def universe(variable):
        points = np.linspace(variable.low, variable.high, definition.resolution + 1)
        vertices = [v for shape in variable.terms.values() for v in shape.vertices]
        return np.unique(np.concatenate([points, vertices]))

    def add_terms(fuzzy_variable, variable):
        for name, shape in variable.terms.items():
            fuzzy_variable[name] = fuzz.trapmf(fuzzy_variable.universe, list(shape.trapezoid))

    antecedents = []
    for variable in definition.inputs:
        antecedent = ctrl.Antecedent(universe(variable), variable.name)
        add_terms(antecedent, variable)
        antecedents.append(antecedent)
    consequent = ctrl.Consequent(universe(definition.output), definition.output.name,
                                 defuzzify_method='centroid')
    add_terms(consequent, definition.output)
    and_func = np.fmin if definition.and_operator == 'min' else np.multiply
    rules = []
    output_names = definition.output.term_names
    for antecedent_terms, output_term in definition.rules:
        condition = None
        for antecedent, variable, index in zip(antecedents, definition.inputs, antecedent_terms):
            term = antecedent[variable.term_names[index]]
            condition = term if condition is None else condition & term
        rules.append(ctrl.Rule(condition, consequent[output_names[output_term]], and_func=and_func))
    return ctrl.ControlSystem(rules), antecedents, consequent
