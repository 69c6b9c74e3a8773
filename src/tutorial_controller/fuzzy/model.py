"""The engine model: variables, terms, rule blocks and rules, as fuzzylite 6.0 defines them (pure).

Every format reader (``formats``) describes an engine as a JSON-able dict, the *spec*::

    {'name': str, 'description': str,
     'inputs':  [{'name', 'enabled', 'range': [low, high], 'lock_range', 'terms': [[name, Class, text]],
                  'position'}],
     'outputs': [{... as inputs, 'aggregation': SNorm | None, 'defuzzifier': [Class, parameter] | None,
                  'default', 'lock_previous'}],
     'rule_blocks': [{'name', 'enabled', 'conjunction', 'disjunction', 'implication', 'activation',
                      'rules': [text]}]}

(``position``: the variable's place among all variables in the file, which a Function term may read
only when defined before it; by default inputs come first.) ``build_engine(spec)`` validates it into an
``Engine``; problems raise ``EngineError`` whose ``where`` is the path of the offending item (e.g.
``('rule_blocks', 0, 'rules', 3)``), which a reader turns into a file line. The evaluator is
``general_controller.GeneralController``; ``compiled`` optimises the engines it fits.
"""
import math
import re

from tutorial_controller.fuzzy.activation import parse_activation
from tutorial_controller.fuzzy.defuzzifiers import INTEGRAL_DEFUZZIFIERS, WEIGHTED_DEFUZZIFIERS
from tutorial_controller.fuzzy.hedges import HEDGES
from tutorial_controller.fuzzy.norms import SNORMS, TNORMS
from tutorial_controller.fuzzy.rules import RULE_KEYWORDS, parse_rule
from tutorial_controller.fuzzy.terms import make_term

WEIGHTED_TYPES = ('Automatic', 'TakagiSugeno', 'Tsukamoto')
DEFAULT_RESOLUTION = 100   # fuzzylite's, for "defuzzifier: Centroid" without a number
# fuzzylite keeps letters, digits, _ and . of a name; rule keywords and hedges would be read as such in a
# rule. A Function builtin (sin, max...) is a fine name: a formula reads it as the function, as fuzzylite.
NAME = re.compile(r'^[A-Za-z0-9_.]+$')
RESERVED = frozenset(RULE_KEYWORDS) | frozenset(HEDGES)


class EngineError(ValueError):
    """A problem in an engine description; ``where`` is the path of the item (for the file line)."""

    def __init__(self, message, where=()):
        ValueError.__init__(self, message)
        self.where = tuple(where)


class InputVariable(object):
    """name, low, high, terms (name -> term, in file order), enabled, lock_range."""

    is_output = False

    def __init__(self, name, low, high, terms, enabled=True, lock_range=False, description=''):
        self.name, self.low, self.high, self.terms = name, low, high, terms
        self.enabled, self.lock_range, self.description = enabled, lock_range, description

    @property
    def term_names(self):
        return list(self.terms)


class OutputVariable(InputVariable):
    is_output = True

    def __init__(self, name, low, high, terms, enabled=True, lock_range=False, description='', aggregation=None,
                 defuzzifier=None, default=math.nan, lock_previous=False):
        InputVariable.__init__(self, name, low, high, terms, enabled, lock_range, description)
        self.aggregation, self.defuzzifier, self.default = aggregation, defuzzifier, default
        self.lock_previous = lock_previous


class RuleBlock(object):
    """name, enabled, conjunction, disjunction, implication (norm names or None), activation
    (``activation.Activation``), rules."""

    def __init__(self, name, enabled, conjunction, disjunction, implication, rules, description='', activation=None):
        self.name, self.enabled, self.rules, self.description = name, enabled, rules, description
        self.conjunction, self.disjunction, self.implication = conjunction, disjunction, implication
        self.activation = activation or parse_activation('General')


class Engine(object):
    """``inputs``, ``outputs`` (variables in evaluation order), ``blocks`` (rule blocks in order)."""

    def __init__(self, name, inputs, outputs, blocks, description=''):
        self.name, self.inputs, self.outputs, self.blocks = name, inputs, outputs, blocks
        self.description = description


def check_name(name, where, what):
    if not isinstance(name, str) or not NAME.match(name) or name in RESERVED:
        raise EngineError('%s name %r: must be made of letters, digits, _ and . and not be a rule keyword '
                          'or hedge' % (what, name), where)
    return name


def _number(value, where, what):
    if isinstance(value, bool):
        raise EngineError('%s: expected a number, got %r' % (what, value), where)
    try:
        return float(value)
    except (TypeError, ValueError):
        raise EngineError('%s: expected a number, got %r' % (what, value), where)


def _norm(name, table, where, what):
    if name is None:
        return None
    if name not in table:
        raise EngineError('%s %r is not supported (supported: %s, none)' % (what, name, ', '.join(sorted(table))),
                          where)
    return name


def _variable(spec, where, role, known):
    name = check_name(spec.get('name'), where, role)
    bounds = spec.get('range', (0.0, 1.0))
    if len(bounds) != 2:
        raise EngineError('%s %s: range must be "low high", got %r' % (role, name, bounds), where + ('range',))
    low, high = (_number(v, where + ('range',), '%s %s range' % (role, name)) for v in bounds)
    terms = {}
    for number, (term_name, kind, text) in enumerate(spec.get('terms', ())):
        term_where = where + ('terms', number)
        check_name(term_name, term_where, 'term')
        if term_name in terms:
            raise EngineError('%s %s: duplicate term %r' % (role, name, term_name), term_where)
        try:
            terms[term_name] = make_term(kind, term_name, text, known)
        except ValueError as error:
            raise EngineError('%s %s: %s' % (role, name, error), term_where)
    return dict(name=name, low=low, high=high, terms=terms, enabled=bool(spec.get('enabled', True)),
                lock_range=bool(spec.get('lock_range', False)), description=spec.get('description', ''))


def _defuzzifier(spec, where, name):
    defuzzifier = spec.get('defuzzifier')
    if defuzzifier is None:
        raise EngineError('output %s: needs a defuzzifier' % name, where)
    kind, parameter = defuzzifier
    if kind in INTEGRAL_DEFUZZIFIERS:
        parameter = parameter or str(DEFAULT_RESOLUTION)
        if not re.match(r'^\d+$', parameter) or int(parameter) < 1:
            raise EngineError('output %s: %s resolution must be a positive integer, got %r'
                              % (name, kind, parameter), where)
        return kind, int(parameter)
    if kind in WEIGHTED_DEFUZZIFIERS:
        parameter = parameter or 'Automatic'
        if parameter not in WEIGHTED_TYPES:
            raise EngineError('output %s: %s type must be one of %s, got %r'
                              % (name, kind, ', '.join(WEIGHTED_TYPES), parameter), where)
        return kind, parameter
    raise EngineError('defuzzifier %r is not supported (supported: %s)'
                      % (kind, ', '.join(INTEGRAL_DEFUZZIFIERS + WEIGHTED_DEFUZZIFIERS)), where)


def build_engine(spec):
    """An Engine from its description; EngineError (with ``where``) on anything unsupported or wrong."""
    specs = [('inputs', i, v) for i, v in enumerate(spec.get('inputs', ()))] + \
            [('outputs', i, v) for i, v in enumerate(spec.get('outputs', ()))]
    names = [v.get('name') for _, _, v in specs]
    for index, name in enumerate(names):
        if name in names[:index]:
            key, number, _ = specs[index]
            raise EngineError('variable names must be unique: %r twice' % (name,), (key, number))
    inputs, outputs, order = [], [], []
    known = []
    for key, number, variable in sorted(specs, key=lambda s: s[2].get('position', len(specs) if s[0] == 'outputs' else -1)):
        where = (key, number)
        fields = _variable(variable, where, key[:-1], list(known))
        if key == 'inputs':
            inputs.append((number, InputVariable(**fields)))
        else:
            aggregation = _norm(variable.get('aggregation'), SNORMS, where + ('aggregation',), 'aggregation')
            defuzzifier = _defuzzifier(variable, where + ('defuzzifier',), fields['name'])
            if defuzzifier[0] in INTEGRAL_DEFUZZIFIERS and aggregation is None:
                raise EngineError('output %s: %s needs an aggregation operator (got none)'
                                  % (fields['name'], defuzzifier[0]), where + ('aggregation',))
            default = _number(variable.get('default', math.nan), where + ('default',),
                              'output %s default' % fields['name'])
            outputs.append((number, OutputVariable(aggregation=aggregation, defuzzifier=defuzzifier, default=default,
                                                   lock_previous=bool(variable.get('lock_previous', False)),
                                                   **fields)))
        known.append(fields['name'])
        order.append((inputs if key == 'inputs' else outputs)[-1][1])
    inputs = [v for _, v in sorted(inputs, key=lambda item: item[0])]
    outputs = [v for _, v in sorted(outputs, key=lambda item: item[0])]
    if not outputs:
        raise EngineError('an engine needs at least one output variable')
    blocks = [_rule_block(b, ('rule_blocks', i), inputs, outputs) for i, b in enumerate(spec.get('rule_blocks', ()))]
    engine = Engine(spec.get('name') or 'fuzzy', inputs, outputs, blocks, spec.get('description', ''))
    engine.order = order   # the variables in file order (what a writer keeps)
    return engine


def _rule_block(spec, where, inputs, outputs):
    conjunction = _norm(spec.get('conjunction'), TNORMS, where + ('conjunction',), 'conjunction')
    disjunction = _norm(spec.get('disjunction'), SNORMS, where + ('disjunction',), 'disjunction')
    implication = _norm(spec.get('implication'), TNORMS, where + ('implication',), 'implication')
    try:
        activation = parse_activation(spec.get('activation'))   # fuzzylite: none means General
    except ValueError as error:
        raise EngineError(str(error), where + ('activation',))
    rules = []
    for number, text in enumerate(spec.get('rules', ())):
        rule_where = where + ('rules', number)
        try:
            rule = parse_rule(text, inputs, outputs)
        except ValueError as error:
            raise EngineError('rule %r: %s' % (text.strip(), error), rule_where)
        if 'and' in rule.operators and conjunction is None:
            raise EngineError('rule %r uses "and" but the rule block has conjunction: none' % text.strip(), rule_where)
        if 'or' in rule.operators and disjunction is None:
            raise EngineError('rule %r uses "or" but the rule block has disjunction: none' % text.strip(), rule_where)
        for proposition in rule.conclusions:
            output = outputs[proposition.index]
            if output.defuzzifier[0] in INTEGRAL_DEFUZZIFIERS and implication is None:
                raise EngineError('rule %r: output %s (%s) needs an implication operator, the rule block has none'
                                  % (text.strip(), output.name, output.defuzzifier[0]), rule_where)
        rules.append(rule)
    return RuleBlock(spec.get('name', ''), bool(spec.get('enabled', True)), conjunction, disjunction,
                     implication, rules, spec.get('description', ''), activation)
