"""The general evaluator: fuzzylite 6.0's ``Engine::process`` over the engine model (pure, no rospy).

``GeneralController(definition)`` evaluates ``definition.engine`` as fuzzylite does:

1. inputs take their values (bounded to the range with ``lock-range``; NaN is a value like any other);
2. every enabled rule block fires its rules in order (activation General): degree = weight * antecedent
   (conjunction for ``and``, disjunction for ``or``, hedges from the term outwards, a disabled variable's
   proposition 0; a proposition on an output reads that output's activation so far); a rule whose degree
   is > 0 by fuzzylite's tolerant comparison (so at least 1e-6) adds (term, degree, implication) to each
   enabled output it concludes, after the conclusion's hedges;
3. every enabled output is defuzzified in order (``defuzzifiers``); with nothing fired it takes its
   previous value (``lock-previous``) or its default; ``lock-range`` bounds it.

The engine is translated once into one Python function (``_Program``: the memberships inlined from the
terms' expressions with their parameters as literals, fuzzylite's NaN-skipping min and max written out,
a weighted output's sums kept as the rules fire, in fuzzylite's order) and run for every evaluation. The
source is made from the validated model alone (numbers as literals, everything else by index), never
from a file's text. Python raises where C gives NaN or inf; an evaluation that raised runs again through
the same translation on numpy float64 (the terms' ``ieee()`` twins, ``numeric.IEEE``), so ``evaluate``
never raises and returns what fuzzylite returns.

A controller keeps the outputs' previous values, as fuzzylite's engine does: one per user (``fresh()``;
``reset()`` forgets them). ``evaluate(*inputs)`` returns the output (or the tuple of outputs).
"""
import math

import numpy as np

from tutorial_controller.fuzzy.defuzzifiers import ClipCentroid, clip_fits, integral, midpoints, weighted
from tutorial_controller.fuzzy.hedges import HEDGES
from tutorial_controller.fuzzy.model import INTEGRAL_DEFUZZIFIERS
from tutorial_controller.fuzzy.norms import ARRAY_NORMS, SNORMS, TNORMS
from tutorial_controller.fuzzy.numeric import ARITHMETIC_ERRORS, IEEE, MACHEPS, NAN, c_div
from tutorial_controller.fuzzy.rules import Proposition
from tutorial_controller.fuzzy.terms import PYTHON_NAMES, Constant, Function, Linear


def clip_outputs(engine):
    """Indices of the outputs ClipCentroid defuzzifies: Centroid, Maximum, Triangle/Trapezoid terms of
    height 1, concluded only by rules without hedges in blocks whose implication is Minimum."""
    fit = {i for i, output in enumerate(engine.outputs) if clip_fits(output)}
    for block in engine.blocks:
        for rule in block.rules:
            for proposition in rule.conclusions:
                if block.implication != 'Minimum' or proposition.hedges:
                    fit.discard(proposition.index)
    return fit


def _safe_membership(term, x):
    try:
        return float(term.membership(x))
    except ARITHMETIC_ERRORS:
        with IEEE():
            return float(term.ieee().membership(np.float64(x)))


def _safe_value(term, x, state):
    try:
        return float(term.value(x, state))
    except ARITHMETIC_ERRORS:
        with IEEE():
            return float(term.ieee().value(np.float64(x), state))


def _propositions(node):
    if isinstance(node, Proposition):
        return [node]
    return _propositions(node[1]) + _propositions(node[2])


# fuzzylite's Op::min and Op::max (NaN skipped) on two names
_MIN = '(%(b)s if %(a)s != %(a)s else (%(a)s if (%(b)s != %(b)s or %(a)s < %(b)s) else %(b)s))'
_MAX = '(%(b)s if %(a)s != %(a)s else (%(a)s if (%(b)s != %(b)s or %(a)s > %(b)s) else %(b)s))'


class _Sampling(object):
    """An integral output's sample points and its static terms' curves there (for one flavour's terms)."""

    def __init__(self, output, terms):
        low, high, resolution = output.low, output.high, output.defuzzifier[1]
        self.grids = [np.array(midpoints(low, high, resolution))]
        if output.defuzzifier[0] == 'Bisector':
            dx = (high - low) / resolution
            self.grids.append(np.array([high - (i + 0.5) * dx for i in range(resolution)]))
        self.curves = {id(t): [np.array([_safe_membership(t, x) for x in g.tolist()]) for g in self.grids]
                       for t in terms if t.static}
        self.output = output

    def defuzzify(self, fired, state):
        output = self.output
        aggregation = ARRAY_NORMS[output.aggregation]
        aggregated = []
        with IEEE():
            for grid_index, grid in enumerate(self.grids):
                mu = np.zeros(len(grid))
                for term, degree, implication in fired:
                    curve = self.curves.get(id(term))
                    values = curve[grid_index] if curve is not None else \
                        np.array([_safe_value(term, x, state) for x in grid.tolist()])
                    mu = aggregation(mu, ARRAY_NORMS[implication](values, np.float64(degree)))
                aggregated.append(mu)
        right = (self.grids[1], aggregated[1]) if len(self.grids) > 1 else (None, None)
        return integral(output.defuzzifier[0], output.low, output.high, self.grids[0], aggregated[0], *right)


def _activation(fired, term, aggregation):
    """An output's activation of ``term`` so far (fuzzylite's Aggregated::activationDegree)."""
    result = 0.0
    for activated, degree, _ in fired:
        if activated is term:
            result = aggregation(result, degree) if aggregation else result + degree
    return result


class _Program(object):
    """The engine as one generated function ``process(inputs, values, previous) -> (values, previous)``;
    ``ieee``: on the terms' numpy twins, for the rerun."""

    def __init__(self, engine, ieee, clip):
        self.engine, self.ieee = engine, ieee
        self.names = {'EPS': MACHEPS, 'NAN': NAN, 'c_div': c_div, 'isfinite': math.isfinite, 'weighted': weighted,
                      'activation': _activation}
        self.names.update(PYTHON_NAMES)
        self.constants = []
        self.lines = []
        self.depth = 1
        self._temporary = 0
        self._generate(clip)
        source = '\n'.join(self.lines) + '\n'
        self.source = source
        exec(compile(source, '<fuzzy engine %s>' % ('ieee' if ieee else 'python'), 'exec'), self.names)
        self.process = self.names['process']

    def constant(self, value):
        """The name under which the generated code reads ``value`` (a term, a function, an output...)."""
        self.constants.append(value)
        name = 'K%d' % (len(self.constants) - 1)
        self.names[name] = value
        return name

    def emit(self, line, extra=0):
        """One line of the generated function, ``extra`` levels deeper than the current ``depth``."""
        self.lines.append('    ' * (self.depth + extra) + line)

    def temporary(self):
        self._temporary += 1
        return 't%d' % self._temporary

    def term(self, term):
        return term.ieee() if self.ieee else term

    def _generate(self, clip):
        engine = self.engine
        outputs = engine.outputs
        self.emit('def process(inputs, values, previous):', -1)
        self.emit('values = list(values)')
        self.emit('previous = list(previous)')
        for index, variable in enumerate(engine.inputs):
            self.emit('x%d = inputs[%d]' % (index, index))
        self._emit_inputs()
        all_terms = [t for v in engine.inputs + outputs for t in v.terms.values()]
        self.reads_names = any(isinstance(t, Function) for t in all_terms) or any(
            not t.static for v in engine.inputs for t in v.terms.values())
        if self.reads_names:
            pairs = ['%r: x%d' % (v.name, i) for i, v in enumerate(engine.inputs)]
            pairs += ['%r: values[%d]' % (v.name, i) for i, v in enumerate(outputs)]
            self.emit('named = {%s}' % ', '.join(pairs))
            self.emit('state = ([%s], named)' % ', '.join('x%d' % i for i in range(len(engine.inputs))))
        else:
            self.emit('state = ([%s], None)' % ', '.join('x%d' % i for i in range(len(engine.inputs))))
        read = set()   # outputs whose activation a rule reads: they keep the list of activations
        used = set()
        for block in engine.blocks:
            if block.enabled:
                for rule in block.rules:
                    for p in _propositions(rule.antecedent):
                        if p.output:
                            read.add(p.index)
                        elif p.term is not None and engine.inputs[p.index].enabled:
                            used.add((p.index, p.term))
        self._emit_memberships(used)
        self.kinds, self.later = {}, {}
        for index, output in enumerate(outputs):
            if not output.enabled:
                continue
            kind = output.defuzzifier[0]
            if index in clip and index not in read:
                self.kinds[index] = 'clip'
                self.emit('L%d = [0.0] * %d' % (index, len(output.terms)))
                self.emit('F%d = False' % index)
            elif kind not in INTEGRAL_DEFUZZIFIERS and index not in read and not any(
                    isinstance(t, Function) for t in output.terms.values()):
                self.kinds[index] = 'sum'   # summed as the rules fire
                self.emit('S%d = W%d = 0.0' % (index, index))
                self.emit('N%d = False' % index)
            elif kind not in INTEGRAL_DEFUZZIFIERS and index not in read and not self.ieee:
                self.kinds[index] = 'later'   # a Function reads the values at defuzzification: summed then
                self.later[index] = []
            else:
                self.kinds[index] = 'list'
                self.emit('f%d = []' % index)
        self._rules_start = len(self.lines)
        for block in engine.blocks:
            if not block.enabled:
                continue
            for rule in block.rules:
                self._emit_rule(rule, block)
        for index, output in enumerate(outputs):
            if output.enabled:
                self._defuzzify(index, output)
        self.emit('return values, previous')

    def _emit_inputs(self):
        """x0, x1, ...: the inputs' values, bounded with lock-range (Op::bound)."""
        for index, variable in enumerate(self.engine.inputs):
            if variable.lock_range:
                self.emit('x%d = %r if x%d > %r else (%r if x%d < %r else x%d)' % (
                    index, variable.high, index, variable.high, variable.low, index, variable.low, index))

    def _emit_memberships(self, used):
        """m<input>_<term>: the memberships the rules read (``used``: (input, term name) pairs); an input's
        NaN test is made once, not in every inlined term."""
        for index, variable in enumerate(self.engine.inputs):
            terms = [('m%d_%d' % (index, position), term) for position, (name, term) in enumerate(variable.terms.items())
                     if (index, name) in used]
            if not terms:
                continue
            x = 'x%d' % index
            inlined = not self.ieee and any(term.EXPRESSION for _, term in terms)
            if inlined:
                self.emit('if %s == %s:' % (x, x))
                self.depth += 1
            for target, term in terms:
                self._emit_membership(target, term, x, number=inlined)
            if inlined:
                self.depth -= 1
                self.emit('else:')
                self.depth += 1
                for target, term in terms:
                    self._emit_membership(target, term, x, number=False)
                self.depth -= 1

    def _emit_membership(self, target, term, x, number):
        inline = None if self.ieee else term.inline(x, number)
        if inline is not None:
            self.emit('%s = %s' % (target, inline))
        elif term.static:
            self.emit('%s = %s(%s)' % (target, self.constant(self.term(term).membership), x))
        else:
            self.emit('%s = %s(%s, state)' % (target, self.constant(self.term(term).value), x))

    def _emit_rule(self, rule, block):
        """d = weight * antecedent; when it fires (fuzzylite's isGt(d, 0): d >= 1e-6), its conclusions."""
        degree = self._antecedent(rule.antecedent, block)
        self.emit('d = %r * %s' % (rule.weight, degree))
        self.emit('if d >= EPS:')
        body = 0
        for proposition in rule.conclusions:
            output = self.engine.outputs[proposition.index]
            if not output.enabled:
                continue
            for hedge in reversed(proposition.hedges):   # the degree modified in place, as fuzzylite
                self.emit('d = %s(d)' % self.constant(HEDGES[hedge]), 1)
            self._conclude(proposition, output, block)
            body += 1
        if not body:
            self.emit('pass', 1)

    def _antecedent(self, node, block):
        """An expression (names and literals, temporaries emitted before) of the node's degree."""
        if isinstance(node, Proposition):
            variable = (self.engine.outputs if node.output else self.engine.inputs)[node.index]
            if not variable.enabled:
                return '0.0'
            hedges = list(reversed(node.hedges))
            if node.term is None:   # "is [hedges] any": the hedges applied to any's 1
                degree = 1.0
                for hedge in hedges[1:]:
                    degree = HEDGES[hedge](degree)
                return repr(float(degree))
            if node.output:
                term = self.term(variable.terms[node.term])
                aggregation = SNORMS.get(variable.aggregation)
                value = 'activation(f%d, %s, %s)' % (node.index, self.constant(term), self.constant(aggregation))
            else:
                value = 'm%d_%d' % (node.index, variable.term_names.index(node.term))
            for hedge in hedges:
                value = '(1.0 - %s)' % value if hedge == 'not' else '%s(%s)' % (self.constant(HEDGES[hedge]), value)
            return value
        operator, left, right = node
        norm = block.conjunction if operator == 'and' else block.disjunction
        a, b = self._antecedent(left, block), self._antecedent(right, block)
        if norm in ('Minimum', 'Maximum'):
            names = []
            for operand in (a, b):
                name = self.temporary()
                self.emit('%s = %s' % (name, operand))
                names.append(name)
            return (_MIN if norm == 'Minimum' else _MAX) % {'a': names[0], 'b': names[1]}
        if norm == 'AlgebraicProduct':
            return '(%s * %s)' % (a, b)
        table = TNORMS if operator == 'and' else SNORMS
        return '%s(%s, %s)' % (self.constant(table[norm]), a, b)

    def _conclude(self, proposition, output, block):
        index = proposition.index
        kind = self.kinds[index]
        term = output.terms[proposition.term]
        if kind == 'clip':
            position = output.term_names.index(proposition.term)
            self.emit('F%d = True' % index, 1)
            self.emit('if d > L%d[%d]:' % (index, position), 1)
            self.emit('L%d[%d] = d' % (index, position), 2)
        elif kind == 'list':
            self.emit('f%d.append((%s, d, %r))' % (index, self.constant(self.term(term)), block.implication), 1)
        elif kind == 'later':
            name = 'g%d_%d' % (index, len(self.later[index]))
            self.later[index].append((name, term))
            self.lines.insert(self._prologue_end(), '    %s = None' % name)   # at the function's top level
            self.emit('%s = d' % name, 1)
        else:
            self.emit('S%d += d * %s' % (index, self._weighted_value(term, output)), 1)
            self.emit('W%d += d' % index, 1)
            self.emit('N%d = True' % index, 1)

    def _prologue_end(self):
        """Where the generated function's first rule begins (a deferred degree is set to None before it)."""
        return self._rules_start

    def _weighted_value(self, term, output, d='d'):
        """z of an activated term at degree ``d`` (Automatic is Tsukamoto in fuzzylite 6.0)."""
        tsukamoto = output.defuzzifier[1] != 'TakagiSugeno'
        if isinstance(term, Function):
            return '(%s)' % term.inline_value(d, 'named', self.constant)
        if d != 'd':
            raise AssertionError('a deferred sum takes Functions only')
        if isinstance(term, Constant):
            return '%r' % float(term.params[0])
        if isinstance(term, Linear):   # fuzzylite's sum in order from 0.0, the constant last
            count = len(self.engine.inputs)
            parts = ['0.0'] + ['%r * x%d' % (float(c), i) for i, c in enumerate(term.params[:count])]
            if len(term.params) > count:
                parts.append('%r' % float(term.params[-1]))
            return '(%s)' % ' + '.join(parts)
        if tsukamoto and term.monotonic:
            inline = None if self.ieee else term.inline_tsukamoto('d', output.low, output.high, self.temporary())
            if inline is not None:
                for statement in inline[0]:
                    self.emit(statement, 1)
                return inline[1]
            return '%s(d, %r, %r, state)' % (self.constant(self.term(term).tsukamoto), output.low, output.high)
        inline = None if self.ieee else term.inline('d')
        return inline if inline is not None else '%s(d)' % self.constant(self.term(term).membership)

    def _deferred_value(self, term, output, d):
        """z of a term other than a Function at the deferred degree named ``d``."""
        tsukamoto = output.defuzzifier[1] != 'TakagiSugeno'
        if tsukamoto and term.monotonic:
            return '%s(%s, %r, %r, state)' % (self.constant(term.tsukamoto), d, output.low, output.high)
        return '%s(%s, state)' % (self.constant(term.value), d)

    def _defuzzify(self, index, output):
        kind = self.kinds[index]
        self.emit('v = values[%d]' % index)
        self.emit('if v - v == 0.0:')   # finite: the previous value
        self.emit('previous[%d] = v' % index, 1)
        if kind == 'clip':
            centroid = ClipCentroid(output)   # Triangles and Trapezoids: never raising, the same in both flavours
            self.emit('if F%d:' % index)
            self.emit('r = %s(L%d)' % (self.constant(centroid.defuzzify), index), 1)
        elif kind == 'later':   # fuzzylite's sums over the activated terms in order, at defuzzification
            self.emit('S = W = 0.0')
            for name, term in self.later[index]:
                z = self._weighted_value(term, output, name) if isinstance(term, Function) else None
                self.emit('if %s is not None:' % name)
                if z is None:   # a term other than a Function in the same output: its value as the rules fired
                    z = self._deferred_value(term, output, name)
                self.emit('S += %s * %s' % (name, z), 1)
                self.emit('W += %s' % name, 1)
            self.emit('if %s:' % (' or '.join('%s is not None' % name for name, _ in self.later[index]) or 'False'))
            if output.defuzzifier[0] == 'WeightedSum':
                self.emit('r = S', 1)
            else:
                self.emit('r = S / W if W != 0.0 else c_div(S, W)', 1)
        elif kind == 'sum':
            self.emit('if N%d:' % index)
            if output.defuzzifier[0] == 'WeightedSum':
                self.emit('r = S%d' % index, 1)
            else:
                self.emit('r = S%d / W%d if W%d != 0.0 else c_div(S%d, W%d)' % ((index,) * 5), 1)
        else:
            self.emit('if f%d:' % index)
            if output.defuzzifier[0] in INTEGRAL_DEFUZZIFIERS:
                sampling = _Sampling(output, [self.term(t) for t in output.terms.values()])
                self.emit('r = %s(f%d, state)' % (self.constant(sampling.defuzzify), index), 1)
            else:
                self.emit('r = weighted(%r, %r, %s, f%d, state)' % (output.defuzzifier[0], output.defuzzifier[1],
                                                                   self.constant(output), index), 1)
        self.emit('else:')
        if output.lock_previous:
            self.emit('r = previous[%d] if previous[%d] == previous[%d] else %r' % (index, index, index,
                                                                                   output.default), 1)
        else:
            self.emit('r = %r' % output.default, 1)
        if output.lock_range:   # Op::bound
            self.emit('r = %r if r > %r else (%r if r < %r else r)' % (output.high, output.high, output.low,
                                                                       output.low))
        self.emit('values[%d] = r' % index)
        if self.reads_names:
            self.emit('named[%r] = r' % output.name)


class GeneralController(object):
    """fuzzylite's Engine::process over a definition's engine; ``evaluate(*inputs)``; keeps the outputs'
    previous values."""

    stateful = True   # previous outputs (lock-previous, Function terms reading outputs): one per user

    def __init__(self, definition, _programs=None):
        self.definition = definition
        engine = self.engine = definition.engine
        self.input_count = len(engine.inputs)
        self.output_count = len(engine.outputs)
        self._programs = _programs if _programs is not None else {}
        if False not in self._programs:
            self._programs[False] = _Program(engine, False, clip_outputs(engine))
        self._process = self._programs[False].process
        self.reset()

    def fresh(self):
        """A new controller of the same definition, without this one's previous outputs."""
        return GeneralController(self.definition, self._programs)

    def reset(self):
        self.values = [NAN] * self.output_count
        self.previous = [NAN] * self.output_count

    def evaluate(self, *inputs):
        values = self._run(inputs)
        return values[0] if self.output_count == 1 else tuple(values)

    def process(self, inputs):
        """The outputs' values for ``inputs`` (one per input variable), fuzzylite's way; never raises
        for a number of inputs that fits."""
        return list(self._run(inputs))

    def _run(self, inputs):
        if len(inputs) != self.input_count:
            raise TypeError('%s takes %d inputs, got %d' % (self.engine.name, self.input_count, len(inputs)))
        try:
            self.values, self.previous = self._process(tuple(map(float, inputs)), self.values, self.previous)
        except ARITHMETIC_ERRORS:
            with IEEE():
                program = self._programs.get(True)
                if program is None:
                    program = self._programs[True] = _Program(self.engine, True, clip_outputs(self.engine))
                values, previous = program.process([np.float64(v) for v in inputs], self.values, self.previous)
            self.values, self.previous = [float(v) for v in values], [float(v) for v in previous]
        return self.values
