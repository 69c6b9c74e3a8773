"""The general fuzzy engine: fuzzylite 6.0's inference, reimplemented for what FLL files use (pure, no rospy).

``build_engine(spec)`` validates an engine description (the JSON-able dict ``fll_reader`` makes from an
FLL file; see ``FuzzyDefinition`` for where it lives) into an ``Engine``; problems raise ``EngineError``
with ``where``, the path of the offending item (e.g. ``('rule_blocks', 0, 'rules', 3)``), which the reader
turns into a file line. ``GeneralController(engine)`` evaluates it the way fuzzylite's ``Engine::process``
does:

1. inputs take their values (bounded to the range if ``lock-range``);
2. every enabled rule block fires its rules in order (activation General): degree = weight * antecedent
   (conjunction for ``and``, disjunction for ``or``, hedges applied from the term outwards; a proposition
   on an output variable reads that output's activation so far, which chains rules); a rule with degree
   > 0 (fuzzylite's tolerant ``>``) adds (term, degree, implication) to each output it concludes;
3. every enabled output is defuzzified in order: integral defuzzifiers (Centroid, Bisector,
   MeanOfMaximum, SmallestOfMaximum, LargestOfMaximum) sample the aggregated implication at ``resolution``
   points, weighted ones (WeightedAverage, WeightedSum; TakagiSugeno, Tsukamoto or Automatic) combine the
   terms' values; with nothing fired the output is its previous value (``lock-previous``) or its default;
   ``lock-range`` bounds it.

A controller keeps the outputs' previous values, as fuzzylite's engine does: one per user (``reset()``
forgets them). ``evaluate(*inputs)`` returns the output (or the tuple of outputs).
"""
import math
import re

import numpy as np

from tutorial_controller.fuzzy import fl_ops
from tutorial_controller.fuzzy.fl_ops import is_gt
from tutorial_controller.fuzzy.fl_terms import make_term

INTEGRAL_DEFUZZIFIERS = ('Centroid', 'Bisector', 'MeanOfMaximum', 'SmallestOfMaximum', 'LargestOfMaximum')
WEIGHTED_DEFUZZIFIERS = ('WeightedAverage', 'WeightedSum')
WEIGHTED_TYPES = ('Automatic', 'TakagiSugeno', 'Tsukamoto')
ACTIVATIONS = ('General',)   # First, Last, Highest, Lowest, Proportional, Threshold: refused
NAME = re.compile(r'^[A-Za-z_][A-Za-z0-9_.]*$')
KEYWORDS = {'if', 'is', 'and', 'or', 'then', 'with'} | set(fl_ops.HEDGES)


class EngineError(ValueError):
    """A problem in an engine description; ``where`` is the path of the item (for the file line)."""

    def __init__(self, message, where=()):
        ValueError.__init__(self, message)
        self.where = tuple(where)


class Variable(object):
    """An input or output variable: name, low, high, terms (name -> term, in file order) and options."""

    def __init__(self, name, low, high, terms, enabled, lock_range):
        self.name, self.low, self.high, self.terms = name, low, high, terms
        self.enabled, self.lock_range = enabled, lock_range

    @property
    def term_names(self):
        return list(self.terms)


class OutputVariable(Variable):
    def __init__(self, name, low, high, terms, enabled, lock_range, aggregation, defuzzifier, default,
                 lock_previous):
        Variable.__init__(self, name, low, high, terms, enabled, lock_range)
        self.aggregation, self.defuzzifier, self.default = aggregation, defuzzifier, default
        self.lock_previous = lock_previous


class Proposition(object):
    """``variable is [hedges] term``: ``output`` says which list ``index`` is in; ``term`` None for 'any'."""

    def __init__(self, output, index, term, hedges):
        self.output, self.index, self.term, self.hedges = output, index, term, hedges


class Rule(object):
    def __init__(self, text, antecedent, conclusions, weight):
        self.text, self.antecedent, self.conclusions, self.weight = text, antecedent, conclusions, weight


class RuleBlock(object):
    def __init__(self, name, enabled, conjunction, disjunction, implication, rules):
        self.name, self.enabled, self.rules = name, enabled, rules
        self.conjunction, self.disjunction, self.implication = conjunction, disjunction, implication


class Engine(object):
    def __init__(self, name, inputs, outputs, blocks):
        self.name, self.inputs, self.outputs, self.blocks = name, inputs, outputs, blocks


def _number(value, where, what):
    if isinstance(value, bool):
        raise EngineError('%s: expected a number, got %r' % (what, value), where)
    try:
        return float(value)
    except (TypeError, ValueError):
        raise EngineError('%s: expected a number, got %r' % (what, value), where)


def _identifier(name, where, what):
    if not isinstance(name, str) or not NAME.match(name) or name in KEYWORDS:
        raise EngineError('%s name %r: must be an identifier and not a rule keyword or hedge' % (what, name), where)
    return name


def _norm(name, table, where, what):
    if name is None:
        return None
    if name not in table:
        raise EngineError('%s %r is not supported (supported: %s, none)' % (what, name, ', '.join(sorted(table))),
                          where)
    return name


def _variable(spec, where, role, names):
    name = _identifier(spec.get('name'), where, role)
    low, high = (_number(v, where + ('range',), '%s %s range' % (role, name)) for v in spec.get('range', ()))
    if not (low < high):
        raise EngineError('%s %s: range must have low < high, got %r' % (role, name, spec.get('range')),
                          where + ('range',))
    terms = {}
    for number, (term_name, kind, text) in enumerate(spec.get('terms', ())):
        term_where = where + ('terms', number)
        _identifier(term_name, term_where, 'term')
        if term_name in terms:
            raise EngineError('%s %s: duplicate term %r' % (role, name, term_name), term_where)
        try:
            terms[term_name] = make_term(kind, term_name, text, names)
        except ValueError as error:
            raise EngineError('%s %s: %s' % (role, name, error), term_where)
    if not terms:
        raise EngineError('%s %s: has no terms' % (role, name), where)
    return name, low, high, terms, bool(spec.get('enabled', True)), bool(spec.get('lock_range', False))


def build_engine(spec):
    """An Engine from its description; EngineError (with ``where``) on anything unsupported or wrong."""
    names = [v.get('name') for v in spec.get('inputs', ()) + spec.get('outputs', ())]
    if len(set(names)) != len(names):
        raise EngineError('variable names must be unique, got %s' % ', '.join(map(str, names)))
    inputs = [Variable(*_variable(v, ('inputs', i), 'input', names)) for i, v in enumerate(spec.get('inputs', ()))]
    outputs = []
    for index, v in enumerate(spec.get('outputs', ())):
        where = ('outputs', index)
        fields = _variable(v, where, 'output', names)
        aggregation = _norm(v.get('aggregation'), fl_ops.SNORMS, where + ('aggregation',), 'aggregation')
        defuzzifier = v.get('defuzzifier')
        if defuzzifier is None:
            raise EngineError('output %s: needs a defuzzifier' % fields[0], where + ('defuzzifier',))
        kind, parameter = defuzzifier
        if kind in INTEGRAL_DEFUZZIFIERS:
            parameter = parameter or '100'
            if not re.match(r'^\d+$', parameter) or int(parameter) < 1:
                raise EngineError('output %s: %s resolution must be a positive integer, got %r'
                                  % (fields[0], kind, parameter), where + ('defuzzifier',))
            defuzzifier = (kind, int(parameter))
            if aggregation is None:
                raise EngineError('output %s: %s needs an aggregation operator (got none)' % (fields[0], kind),
                                  where + ('aggregation',))
        elif kind in WEIGHTED_DEFUZZIFIERS:
            parameter = parameter or 'Automatic'
            if parameter not in WEIGHTED_TYPES:
                raise EngineError('output %s: %s type must be one of %s, got %r'
                                  % (fields[0], kind, ', '.join(WEIGHTED_TYPES), parameter), where + ('defuzzifier',))
            defuzzifier = (kind, parameter)
        else:
            raise EngineError('defuzzifier %r is not supported (supported: %s)'
                              % (kind, ', '.join(INTEGRAL_DEFUZZIFIERS + WEIGHTED_DEFUZZIFIERS)), where + ('defuzzifier',))
        default = _number(v.get('default', math.nan), where + ('default',), 'output %s default' % fields[0])
        outputs.append(OutputVariable(*fields, aggregation=aggregation, defuzzifier=defuzzifier, default=default,
                                      lock_previous=bool(v.get('lock_previous', False))))
    if not inputs or not outputs:
        raise EngineError('an engine needs at least one input and one output variable')
    blocks = [_rule_block(b, ('rule_blocks', i), inputs, outputs) for i, b in enumerate(spec.get('rule_blocks', ()))]
    if not any(block.rules for block in blocks):
        raise EngineError('the engine has no rules')
    return Engine(spec.get('name', 'fuzzy'), inputs, outputs, blocks)


def _rule_block(spec, where, inputs, outputs):
    conjunction = _norm(spec.get('conjunction'), fl_ops.TNORMS, where + ('conjunction',), 'conjunction')
    disjunction = _norm(spec.get('disjunction'), fl_ops.SNORMS, where + ('disjunction',), 'disjunction')
    implication = _norm(spec.get('implication'), fl_ops.TNORMS, where + ('implication',), 'implication')
    activation = spec.get('activation', 'General')
    if activation in fl_ops.TNORMS:   # fuzzylite 4/5 (QtFuzzyLite 4, the chapter's): activation meant implication
        raise EngineError('activation %r is a T-norm: a fuzzylite 4/5 file, where activation meant the '
                          'implication; save it with QtFuzzyLite 6 (or write implication: %s, activation: General)'
                          % (activation, activation), where + ('activation',))
    if activation not in ACTIVATIONS:
        raise EngineError('activation %r is not supported (supported: %s)' % (activation, ', '.join(ACTIVATIONS)),
                          where + ('activation',))
    rules = []
    for number, text in enumerate(spec.get('rules', ())):
        rule_where = where + ('rules', number)
        try:
            rule = parse_rule(text, inputs, outputs)
        except ValueError as error:
            raise EngineError('rule %r: %s' % (text.strip(), error), rule_where)
        operators = _operators(rule.antecedent)
        if 'and' in operators and conjunction is None:
            raise EngineError('rule %r uses "and" but the rule block has conjunction: none' % text.strip(), rule_where)
        if 'or' in operators and disjunction is None:
            raise EngineError('rule %r uses "or" but the rule block has disjunction: none' % text.strip(), rule_where)
        for proposition in rule.conclusions:
            output = outputs[proposition.index]
            if output.defuzzifier[0] in INTEGRAL_DEFUZZIFIERS and implication is None:
                raise EngineError('rule %r: output %s (%s) needs an implication operator, the rule block has none'
                                  % (text.strip(), output.name, output.defuzzifier[0]), rule_where)
        rules.append(rule)
    return RuleBlock(spec.get('name', ''), bool(spec.get('enabled', True)), conjunction, disjunction,
                     implication, rules)


def _operators(node):
    if isinstance(node, Proposition):
        return set()
    return {node[0]} | _operators(node[1]) | _operators(node[2])


_RULE = re.compile(r'^\s*if\s+(?P<antecedent>.+?)\s+then\s+(?P<consequent>.+?)(?:\s+with\s+(?P<weight>\S+))?\s*$')


def parse_rule(text, inputs, outputs):
    """'if A then C [with w]'; A: propositions with and/or and parentheses ('and' binds tighter)."""
    match = _RULE.match(text)
    if not match:
        raise ValueError('expected "if <antecedent> then <consequent> [with <weight>]"')
    weight = 1.0
    if match.group('weight') is not None:
        try:
            weight = float(match.group('weight'))
        except ValueError:
            raise ValueError('weight %r is not a number' % match.group('weight'))
        if not 0.0 <= weight <= 1.0:
            raise ValueError('weight %r outside [0, 1]' % weight)
    tokens = match.group('antecedent').replace('(', ' ( ').replace(')', ' ) ').split()
    position = [0]

    def peek():
        return tokens[position[0]] if position[0] < len(tokens) else None

    def take():
        position[0] += 1
        return tokens[position[0] - 1]

    def joined(operator, operand):
        """Left-associative chain of ``operand`` joined by ``operator``."""
        def parse():
            node = operand()
            while peek() == operator:
                take()
                node = (operator, node, operand())
            return node
        return parse

    def primary():
        if peek() == '(':
            take()
            node = disjunction()
            if peek() != ')':
                raise ValueError('missing ")"')
            take()
            return node
        return proposition(tokens, position, inputs + outputs, len(inputs), antecedent=True)

    disjunction = joined('or', joined('and', primary))
    antecedent = disjunction()
    if peek() is not None:
        raise ValueError('unexpected %r in the antecedent' % peek())
    conclusions = []
    words = match.group('consequent').split()
    place = [0]
    while True:
        conclusions.append(proposition(words, place, outputs, 0, antecedent=False))
        if place[0] == len(words):
            break
        if words[place[0]] != 'and':
            raise ValueError('unexpected %r in the consequent (conclusions are joined by "and")' % words[place[0]])
        place[0] += 1
    return Rule(text.strip(), antecedent, conclusions, weight)


def proposition(tokens, position, variables, input_count, antecedent):
    """Reads 'variable is [hedge...] term' at tokens[position[0]]; advances position."""
    def take(what):
        if position[0] >= len(tokens):
            raise ValueError('expected %s at the end' % what)
        position[0] += 1
        return tokens[position[0] - 1]
    name = take('a variable')
    lookup = {v.name: i for i, v in enumerate(variables)}
    if name not in lookup:
        raise ValueError('unknown %svariable %r (known: %s)' % ('' if antecedent else 'output ', name,
                                                                ', '.join(v.name for v in variables)))
    index = lookup[name]
    if take('"is"') != 'is':
        raise ValueError('expected "is" after %r' % name)
    hedges = []
    while position[0] < len(tokens) and tokens[position[0]] in fl_ops.HEDGES:
        hedges.append(take('a hedge'))
        if hedges[-1] == 'any':
            break
    variable = variables[index]
    term = None
    if not hedges or hedges[-1] != 'any':
        term = take('a term')
        if term not in variable.terms:
            raise ValueError('%s has no term %r (terms: %s)' % (name, term, ', '.join(variable.term_names)))
    elif not antecedent:
        raise ValueError('"any" cannot conclude a rule')
    is_output = index >= input_count
    return Proposition(is_output, index - input_count if is_output else index, term, tuple(hedges))


class GeneralController(object):
    """fuzzylite's Engine::process over an Engine; ``evaluate(*inputs)``; keeps the previous outputs."""

    stateful = True   # previous outputs (lock-previous, Function terms of outputs): one controller per user

    def __init__(self, definition):
        self.definition = definition
        engine = self.engine = definition.engine
        self.input_count = len(engine.inputs)
        self.output_count = len(engine.outputs)
        self._samples = [self._sampling(output) for output in engine.outputs]
        self.reset()

    def fresh(self):
        """A new controller of the same definition, without this one's previous outputs."""
        return GeneralController(self.definition)

    def reset(self):
        self.values = [math.nan] * self.output_count
        self.previous = [math.nan] * self.output_count

    @staticmethod
    def _sampling(output):
        """Sample points of an integral defuzzifier and each x-only term's membership there."""
        kind, resolution = output.defuzzifier
        if kind not in INTEGRAL_DEFUZZIFIERS:
            return None
        low, high = output.low, output.high
        dx = (high - low) / resolution
        if kind == 'Bisector':
            grids = [[low + (i + 0.5) * dx for i in range(resolution)], [high - (i + 0.5) * dx for i in range(resolution)]]
        else:
            grids = [[low + (i + 0.5) * dx for i in range(resolution)]]
        grids = [np.array(grid) for grid in grids]
        curves = {name: [np.array([term.membership(x) for x in grid]) for grid in grids]
                  for name, term in output.terms.items() if term.static}
        return grids, curves

    def evaluate(self, *inputs):
        values = self.process(inputs)
        return values[0] if self.output_count == 1 else tuple(values)

    def process(self, inputs):
        engine = self.engine
        if len(inputs) != self.input_count:
            raise TypeError('%s takes %d inputs, got %d' % (engine.name, self.input_count, len(inputs)))
        crisp = []
        for variable, value in zip(engine.inputs, inputs):
            value = float(value)
            if value != value:
                raise ValueError('%s = NaN' % variable.name)
            if variable.lock_range:
                value = min(max(value, variable.low), variable.high)
            crisp.append(value)
        named = {v.name: x for v, x in zip(engine.inputs, crisp)}
        named.update((v.name, x) for v, x in zip(engine.outputs, self.values))
        state = (crisp, named)
        fired = [[] for _ in engine.outputs]
        for block in engine.blocks:
            if not block.enabled:
                continue
            conjunction = fl_ops.TNORMS.get(block.conjunction)
            disjunction = fl_ops.SNORMS.get(block.disjunction)
            for rule in block.rules:
                degree = rule.weight * self._degree(rule.antecedent, crisp, fired, conjunction, disjunction)
                if not is_gt(degree, 0.0):
                    continue
                for proposition in rule.conclusions:
                    if not engine.outputs[proposition.index].enabled:
                        continue
                    for hedge in reversed(proposition.hedges):   # fuzzylite modifies the degree in place
                        degree = fl_ops.HEDGES[hedge](degree)
                    fired[proposition.index].append((proposition.term, degree, block.implication))
        for index, output in enumerate(engine.outputs):
            if not output.enabled:
                continue
            if math.isfinite(self.values[index]):
                self.previous[index] = self.values[index]
            if fired[index]:
                result = self._defuzzify(index, output, fired[index], state)
            else:
                previous = self.previous[index]
                result = previous if output.lock_previous and previous == previous else output.default
            if output.lock_range and result == result:
                result = min(max(result, output.low), output.high)
            self.values[index] = result
            named[output.name] = result
        return list(self.values)

    def _degree(self, node, crisp, fired, conjunction, disjunction):
        if isinstance(node, Proposition):
            hedges = node.hedges
            if hedges and hedges[-1] == 'any':
                result = fl_ops.HEDGES['any'](math.nan)
                for hedge in reversed(hedges[:-1]):
                    result = fl_ops.HEDGES[hedge](result)
                return result
            if node.output:
                output = self.engine.outputs[node.index]
                if not output.enabled:
                    return 0.0
                aggregation = fl_ops.SNORMS.get(output.aggregation)
                result = 0.0
                for term, degree, _ in fired[node.index]:
                    if term == node.term:
                        result = aggregation(result, degree) if aggregation else result + degree
            else:
                variable = self.engine.inputs[node.index]
                if not variable.enabled:
                    return 0.0
                result = variable.terms[node.term].membership(crisp[node.index])
            for hedge in reversed(hedges):
                result = fl_ops.HEDGES[hedge](result)
            return result
        operator, left, right = node
        norm = conjunction if operator == 'and' else disjunction
        return norm(self._degree(left, crisp, fired, conjunction, disjunction),
                    self._degree(right, crisp, fired, conjunction, disjunction))

    def _defuzzify(self, index, output, fired, state):
        kind, parameter = output.defuzzifier
        if kind in WEIGHTED_DEFUZZIFIERS:
            return _weighted(kind, parameter, output, fired, state)
        grids, curves = self._samples[index]
        aggregation = fl_ops.ARRAY_NORMS[output.aggregation]
        aggregated = []
        for grid_index, grid in enumerate(grids):
            mu = np.zeros(len(grid))
            for term_name, degree, implication in fired:
                curve = curves.get(term_name)
                if curve is None:   # a term of the engine's variables (Function): sampled now
                    term = output.terms[term_name]
                    values = np.array([term.value(x, state) for x in grid])
                else:
                    values = curve[grid_index]
                mu = aggregation(mu, fl_ops.ARRAY_NORMS[implication](values, degree))
            aggregated.append(mu)
        return _integral(kind, output.low, output.high, grids, aggregated)


def _weighted(kind, kind_type, output, fired, state):
    if kind_type == 'Automatic':
        kind_type = 'TakagiSugeno' if output.terms[fired[0][0]].takagi_sugeno else 'Tsukamoto'
    total = weights = 0.0
    for term_name, w, _ in fired:
        term = output.terms[term_name]
        if kind_type == 'Tsukamoto' and term.monotonic:
            z = term.tsukamoto(w, output.low, output.high)
        else:
            z = term.value(w, state)
        total += w * z
        weights += w
    if kind == 'WeightedSum':
        return total
    return total / weights if weights != 0.0 else math.nan


def _integral(kind, low, high, grids, aggregated):
    """fuzzylite's integral defuzzifiers over the sampled aggregate (NaN where fuzzylite divides 0 by 0)."""
    xs, ys = grids[0], aggregated[0]
    if kind == 'Centroid':
        area = float(ys.sum())
        return float((xs * ys).sum()) / area if area != 0.0 else math.nan
    if kind == 'Bisector':
        left_ys, right_ys = aggregated[0].tolist(), aggregated[1].tolist()
        left_xs, right_xs = grids[0].tolist(), grids[1].tolist()
        left = right = 0
        left_area = right_area = 0.0
        x_left, x_right = low, high
        for _ in range(len(left_xs)):
            if fl_ops.is_le(left_area, right_area):
                x_left = left_xs[left]
                left_area += left_ys[left]
                left += 1
            else:
                x_right = right_xs[right]
                right_area += right_ys[right]
                right += 1
        total = left_area + right_area
        return (left_area * x_right + right_area * x_left) / total if total != 0.0 else math.nan
    return _maximum(kind, xs.tolist(), ys.tolist())


def _maximum(kind, xs, ys):
    """Smallest, largest or mean of maximum, sequentially as fuzzylite scans (tolerant comparisons inlined:
    y > m means y - m >= MACHEPS, y == m means |y - m| < MACHEPS)."""
    eps = fl_ops.MACHEPS
    y_max = -1.0
    smallest = largest = math.nan
    if kind == 'SmallestOfMaximum':
        for x, y in zip(xs, ys):
            if y - y_max >= eps:
                y_max, smallest = y, x
        return smallest
    if kind == 'LargestOfMaximum':
        for x, y in zip(xs, ys):
            if y - y_max > -eps:
                y_max, largest = y, x
        return largest
    same_plateau = False
    for x, y in zip(xs, ys):
        difference = y - y_max
        if difference >= eps:
            y_max, smallest, largest, same_plateau = y, x, x, True
        elif difference > -eps:
            if same_plateau:
                largest = x
        else:
            same_plateau = False
    return (largest + smallest) / 2.0
