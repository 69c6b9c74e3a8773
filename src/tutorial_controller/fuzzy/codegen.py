"""The code generator: every piece of Python the fuzzy package writes and compiles at run time is made here,
and only here (pure, no rospy).

It generates three things, from the validated engine model alone (numbers as literals, everything else
by index or by a name bound to an object; never a file's text):

* ``term_method``: a term class's ``membership`` (and Tsukamoto inverse) compiled from its one-expression
  template (``terms.base.Term.EXPRESSION``), so the method and the inlined code compute the same
  operations, to the bit;
* ``EngineProgram``: an engine as one function ``process(inputs, values, previous) -> (values,
  previous)``, fuzzylite 6.0's ``Engine::process`` written out for that engine: memberships inlined with
  their parameters as literals, fuzzylite's NaN-skipping min and max written out, each rule block's
  activation method as straight-line code, a weighted output's sums kept as the rules fire, in fuzzylite's
  order. ``general_controller.GeneralController`` runs it;
* ``FastPathProgram``: the same translation for the engines ``compiled.rule_table`` takes, without the
  outputs' memory and with each rule behind the tests its inputs' memberships must pass for it to fire.

Why generate code: an interpreter walking the model costs a Python call per term, norm and rule; the
generated function costs one call per evaluation. The speed this buys is measured in docs/benchmarks.md
("Code generation", ``lab/fuzzy_bench.py``'s ``fuzzy_code_generation``).

Python raises where C gives NaN or inf: ``EngineProgram(engine, ieee=True)`` is the same translation on
the terms' numpy float64 twins (``numeric.IEEE``), which the controller runs when the plain one raised.
The source of a program is kept (``source``) for reading and debugging.
"""
import ast
import math
import re

import numpy as np

from tutorial_controller.fuzzy.activation import heap_order
from tutorial_controller.fuzzy.defuzzifiers import (INTEGRAL_DEFUZZIFIERS, ClipCentroid, SampledOutput,
                                                    activation_degree, weighted)
from tutorial_controller.fuzzy.hedges import HEDGES
from tutorial_controller.fuzzy.norms import SNORMS, TNORMS
from tutorial_controller.fuzzy.numeric import MACHEPS, NAN, c_div, c_exp, is_ge
from tutorial_controller.fuzzy.rules import Proposition, and_chain, propositions
from tutorial_controller.fuzzy.unparse import unparse

# The names generated code may use besides its own: a term EXPRESSION's functions and constants (Python's,
# and numpy's for the IEEE twins), and the runtime helpers of a program.
# Python's sqrt raises below 0 where C gives NaN: the evaluation then runs again on the IEEE twins (as
# for log), which is rarer and cheaper than a Python-level sqrt in every evaluation.
PYTHON_NAMES = {'EPS': MACHEPS, 'nan': math.nan, 'inf': math.inf, 'PI': 4.0 * math.atan(1.0), 'exp': c_exp,
                'pow': math.pow, 'sqrt': math.sqrt, 'cos': math.cos, 'log': math.log}
IEEE_NAMES = dict(PYTHON_NAMES, exp=np.exp, pow=np.power, sqrt=np.sqrt, cos=np.cos, log=np.log)
_RUNTIME = {'NAN': NAN, 'c_div': c_div, 'is_ge': is_ge, 'isfinite': math.isfinite, 'weighted': weighted,
            'activation': activation_degree, 'heap_order': heap_order}
_IDENTIFIER = re.compile(r'[A-Za-z_][A-Za-z0-9_]*')


def compile_source(source, names, label):
    """The namespace after running ``source`` (generated here, from the model) with ``names`` bound."""
    namespace = dict(names)
    exec(compile(source, '<fuzzy %s>' % label, 'exec'), namespace)
    return namespace


def substitute(template, names):
    """``template`` with each identifier in ``names`` replaced by its text."""
    return _IDENTIFIER.sub(lambda m: names.get(m.group(0), m.group(0)), template)


def term_method(expression, parameters, ieee, arguments='x', lets=()):
    """A method returning ``expression`` of ``arguments``, the term's parameters and h (its height),
    after the assignments ``lets``; on numpy's functions with ``ieee``."""
    source = 'def method(self, %s):\n    %s, = self._values\n%s    return %s\n' % (
        arguments, ', '.join(tuple(parameters) + ('h',)), ''.join('    %s = %s\n' % let for let in lets), expression)
    return compile_source(source, IEEE_NAMES if ieee else PYTHON_NAMES, 'term method')['method']


def memberships_function(terms):
    """``f(x) -> [membership of each term at x]``, the terms' expressions inlined (terms with EXPRESSION)."""
    source = 'def memberships(x):\n    return [%s]\n' % ', '.join(term.inline('x') for term in terms)
    return compile_source(source, PYTHON_NAMES, 'memberships')['memberships']


_OPERATORS = {ast.Add: lambda a, b: a + b, ast.Sub: lambda a, b: a - b, ast.Mult: lambda a, b: a * b,
              ast.Div: lambda a, b: a / b, ast.Lt: lambda a, b: a < b, ast.LtE: lambda a, b: a <= b,
              ast.Gt: lambda a, b: a > b, ast.GtE: lambda a, b: a >= b, ast.Eq: lambda a, b: a == b,
              ast.NotEq: lambda a, b: a != b}
_CONSTANTS = {'EPS': MACHEPS, 'inf': math.inf, 'nan': math.nan}


class _Fold(ast.NodeTransformer):
    """Folds what the literals decide (a comparison of two numbers, a branch it picks), as Python would
    compute it at run time: the expressions have no side effects, so the result is the same."""

    def visit_Name(self, node):
        return ast.Constant(_CONSTANTS[node.id]) if node.id in _CONSTANTS else node

    def visit_UnaryOp(self, node):
        self.generic_visit(node)
        if isinstance(node.op, ast.USub) and isinstance(node.operand, ast.Constant):
            return ast.Constant(-node.operand.value)
        return node

    def visit_BinOp(self, node):
        self.generic_visit(node)
        if isinstance(node.left, ast.Constant) and isinstance(node.right, ast.Constant) and type(node.op) in _OPERATORS:
            try:
                return ast.Constant(_OPERATORS[type(node.op)](node.left.value, node.right.value))
            except ArithmeticError:
                return node
        # x * 1.0, 1.0 * x, x / 1.0 and x - 0.0 are x for every float x (-0.0, inf and NaN too): left out
        if isinstance(node.op, ast.Mult) and _is(node.left, 1.0):
            return node.right
        if isinstance(node.op, (ast.Mult, ast.Div)) and _is(node.right, 1.0):
            return node.left
        if isinstance(node.op, ast.Sub) and _is(node.right, 0.0):
            return node.left
        return node

    def visit_Compare(self, node):
        self.generic_visit(node)
        if len(node.ops) == 1 and type(node.ops[0]) in _OPERATORS and isinstance(node.left, ast.Constant) \
                and isinstance(node.comparators[0], ast.Constant):
            return ast.Constant(_OPERATORS[type(node.ops[0])](node.left.value, node.comparators[0].value))
        return node

    def visit_BoolOp(self, node):   # the operands are comparisons: True or False
        self.generic_visit(node)
        decisive = isinstance(node.op, ast.Or)
        values = []
        for value in node.values:
            if isinstance(value, ast.Constant):
                if bool(value.value) == decisive:
                    return ast.Constant(decisive)
                continue
            values.append(value)
        if not values:
            return ast.Constant(not decisive)
        return values[0] if len(values) == 1 else ast.BoolOp(node.op, values)

    def visit_IfExp(self, node):
        self.generic_visit(node)
        if isinstance(node.test, ast.Constant):
            return node.body if node.test.value else node.orelse
        return node


def _is(node, value):
    """Whether ``node`` is the float constant ``value`` (+0.0 for 0.0, not -0.0)."""
    return isinstance(node, ast.Constant) and type(node.value) is float and node.value == value \
        and math.copysign(1.0, node.value) == math.copysign(1.0, value)


def folded(expression):
    """``expression`` with what its literals decide computed (see _Fold), parenthesized."""
    return '(%s)' % unparse(_Fold().visit(ast.parse(expression, mode='eval')))


# fuzzylite's Op::min and Op::max (NaN skipped) on two names
_MIN = '(%(b)s if %(a)s != %(a)s else (%(a)s if (%(b)s != %(b)s or %(a)s < %(b)s) else %(b)s))'
_MAX = '(%(b)s if %(a)s != %(a)s else (%(a)s if (%(b)s != %(b)s or %(a)s > %(b)s) else %(b)s))'


def clip_outputs(engine):
    """Indices of the outputs ClipCentroid defuzzifies: Centroid, Maximum, Triangle/Trapezoid terms of
    height 1, concluded only by rules without hedges in blocks whose implication is Minimum."""
    fit = {i for i, output in enumerate(engine.outputs) if ClipCentroid.fits(output)}
    for block in engine.blocks:
        for rule in block.rules:
            for proposition in rule.conclusions:
                if block.implication != 'Minimum' or proposition.hedges:
                    fit.discard(proposition.index)
    return fit


class EngineProgram(object):
    """The engine as one generated function ``process(inputs, values, previous) -> (values, previous)``
    (``source``: its text); ``ieee``: on the terms' numpy twins, for the rerun."""

    def __init__(self, engine, ieee=False):
        self.engine, self.ieee = engine, ieee
        self.names = dict(PYTHON_NAMES, EPS=MACHEPS, **_RUNTIME)
        self.constants = []
        self.lines = []
        self.depth = 1
        self._temporary = 0
        self._generate(clip_outputs(engine))
        self.source = '\n'.join(self.lines) + '\n'
        self.process = compile_source(self.source, self.names, 'engine %s' % ('ieee' if ieee else 'python'))['process']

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
        self.emit('def process(inputs, values, previous):', -1)   # values: the outputs' last, never written
        if any(v.lock_previous for v in outputs):   # only lock-previous reads the previous values
            self.emit('previous = list(previous)')
        for index, variable in enumerate(engine.inputs):
            self.emit('x%d = inputs[%d]' % (index, index))
        self._emit_inputs()
        all_terms = [t for v in engine.inputs + outputs for t in v.terms.values()]
        self.reads_names = any(t.kind == 'Function' for t in all_terms) or any(
            not t.static for v in engine.inputs for t in v.terms.values())
        if self.reads_names:
            pairs = ['%r: x%d' % (v.name, i) for i, v in enumerate(engine.inputs)]
            pairs += ['%r: values[%d]' % (v.name, i) for i, v in enumerate(outputs)]
            self.emit('named = {%s}' % ', '.join(pairs))
            self.emit('state = ([%s], named)' % ', '.join('x%d' % i for i in range(len(engine.inputs))))
        else:
            self.emit('state = ([%s], None)' % ', '.join('x%d' % i for i in range(len(engine.inputs))))
        state_line = len(self.lines) - 1
        read = set()      # outputs whose activation a rule reads: they keep the list of activations
        reordered = set()  # outputs concluded by a block that fires its rules out of their order
        used = set()
        for block in engine.blocks:
            if block.enabled:
                for rule in block.rules:
                    for p in propositions(rule.antecedent):
                        if p.output:
                            read.add(p.index)
                        elif p.term is not None and engine.inputs[p.index].enabled:
                            used.add((p.index, p.term))
                    if block.activation.name in ('Highest', 'Lowest'):
                        reordered.update(p.index for p in rule.conclusions)
        self._emit_memberships(used)
        # the outputs a rule may add to at a degree below 1e-6: a conclusion's hedges modify the degree in
        # place, for it and the rule's later conclusions (fuzzylite's Consequent::modify)
        self.hedged = {p.index for b in engine.blocks for r in b.rules if any(q.hedges for q in r.conclusions)
                       for p in r.conclusions}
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
                    t.kind == 'Function' for t in output.terms.values()):
                self.kinds[index] = 'sum'   # summed as the rules fire
                self.emit('S%d = W%d = 0.0' % (index, index))
                if index in self.hedged:   # else W > 0 says a rule fired: every degree added is >= 1e-6
                    self.emit('N%d = False' % index)
            elif kind not in INTEGRAL_DEFUZZIFIERS and index not in read and index not in reordered and not self.ieee:
                self.kinds[index] = 'later'   # a Function reads the values at defuzzification: summed then
                self.later[index] = []
            else:
                self.kinds[index] = 'list'
                self.emit('f%d = []' % index)
        self._rules_start = len(self.lines)
        for block in engine.blocks:
            if block.enabled:
                self._emit_block(block)
        for index, output in enumerate(outputs):
            if output.enabled:
                self._defuzzify(index, output)
        self.emit('return [%s], previous' % ', '.join('r%d' % i if v.enabled else 'values[%d]' % i
                                                      for i, v in enumerate(outputs)))
        if not any(re.search(r'\bstate\b', line) for line in self.lines[state_line + 1:]):
            del self.lines[state_line]   # nothing reads the engine's state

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
            terms = [('m%d_%d' % (index, position), term)
                     for position, (name, term) in enumerate(variable.terms.items()) if (index, name) in used]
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

    def _emit_block(self, block):
        """A rule block's rules as its activation method fires them (``activation``)."""
        activation = block.activation
        name = activation.name
        if not block.rules:
            return
        if name == 'General':
            for rule in block.rules:
                self._emit_degree(rule, block)
                self._emit_fired(rule, block, 'd >= EPS')
        elif name in ('First', 'Last'):
            counter = self.temporary()
            self.emit('%s = 0' % counter)
            test = '%s < %d and d >= EPS and is_ge(d, %r)' % (counter, activation.count, activation.threshold)
            for rule in (block.rules if name == 'First' else block.rules[::-1]):
                self._emit_degree(rule, block)
                self._emit_fired(rule, block, test, after='%s += 1' % counter)
        elif name == 'Threshold':
            fires = self.constant(activation.fires)
            for rule in block.rules:
                self._emit_degree(rule, block)
                self._emit_fired(rule, block, 'd >= EPS and %s(d)' % fires)
        else:   # every degree first, then the rules fired in the method's order
            degrees = self.temporary()
            self.emit('%s = []' % degrees)
            for index, rule in enumerate(block.rules):
                self._emit_degree(rule, block)
                if name == 'Proportional':
                    self.emit('%s.append(d)' % degrees)
                else:
                    self.emit('if d >= EPS:')
                    self.emit('%s.append((%d, d))' % (degrees, index), 1)
            if name == 'Proportional':   # each degree over their sum, summed in order from 0.0 as fuzzylite
                total = self.temporary()
                self.emit('%s = 0.0' % total)
                self.emit('for d in %s:' % degrees)
                self.emit('%s += d' % total, 1)
                self.emit('for k, d in enumerate(%s):' % degrees)
                self.emit('d = d / %s if %s != 0.0 else c_div(d, %s)' % (total, total, total), 1)
            else:
                self.emit('for k, d in heap_order(%s, %d, %r):' % (degrees, activation.count, name == 'Highest'))
            self.depth += 1
            for index, rule in enumerate(block.rules):
                self.emit('%s k == %d:' % ('if' if index == 0 else 'elif', index))
                self.depth += 1
                self._emit_fired(rule, block, 'd >= EPS')
                self.depth -= 1
            self.depth -= 1

    def _emit_degree(self, rule, block):
        """d = weight * antecedent."""
        antecedent = self._antecedent(rule.antecedent, block)
        self.emit('d = %s' % antecedent if rule.weight == 1.0 else 'd = %r * %s' % (rule.weight, antecedent))

    def _emit_fired(self, rule, block, test, after=None):
        """When ``test`` holds (fuzzylite's Rule::trigger: isGt(d, 0), that is d >= 1e-6, and the
        activation's own test), the rule's conclusions."""
        self.emit('if %s:' % test)
        self.depth += 1
        body = 0
        for proposition in rule.conclusions:
            output = self.engine.outputs[proposition.index]
            if not output.enabled:
                continue
            for hedge in reversed(proposition.hedges):   # the degree modified in place, as fuzzylite
                self.emit('d = %s(d)' % self.constant(HEDGES[hedge]))
            self._conclude(proposition, output, block)
            body += 1
        if after:
            self.emit(after)
        elif not body:
            self.emit('pass')
        self.depth -= 1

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
        """The activated term at degree d added to its output (as the output's kind keeps them)."""
        index = proposition.index
        kind = self.kinds[index]
        term = output.terms[proposition.term]
        if kind == 'clip':
            position = output.term_names.index(proposition.term)
            self.emit('F%d = True' % index)
            self.emit('if d > L%d[%d]:' % (index, position))
            self.emit('L%d[%d] = d' % (index, position), 1)
        elif kind == 'list':
            self.emit('f%d.append((%s, d, %r))' % (index, self.constant(self.term(term)), block.implication))
        elif kind == 'later':
            name = 'g%d_%d' % (index, len(self.later[index]))
            self.later[index].append((name, term))
            self.lines.insert(self._rules_start, '    %s = None' % name)   # at the function's top level
            self.emit('%s = d' % name)
        else:
            self.emit('S%d += d * %s' % (index, self._weighted_value(term, output)))
            self.emit('W%d += d' % index)
            if index in self.hedged:
                self.emit('N%d = True' % index)

    def _weighted_value(self, term, output, d='d'):
        """z of an activated term at degree ``d`` (Automatic is Tsukamoto in fuzzylite 6.0), the statements
        it needs emitted first."""
        tsukamoto = output.defuzzifier[1] != 'TakagiSugeno'
        if term.kind == 'Function':
            return '(%s)' % term.inline_value(d, 'named', self.constant)
        if d != 'd':
            raise AssertionError('a deferred sum takes Functions only')
        if term.kind == 'Constant':
            return '%r' % float(term.params[0])
        if term.kind == 'Linear':   # fuzzylite's sum in order from 0.0, the constant last
            count = len(self.engine.inputs)
            parts = ['0.0'] + ['%r * x%d' % (float(c), i) for i, c in enumerate(term.params[:count])]
            if len(term.params) > count:
                parts.append('%r' % float(term.params[-1]))
            return '(%s)' % ' + '.join(parts)
        if tsukamoto and term.monotonic:
            inline = None if self.ieee else term.inline_tsukamoto('d', output.low, output.high, self.temporary())
            if inline is not None:
                for statement in inline[0]:
                    self.emit(statement)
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
        if output.lock_previous:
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
                z = self._weighted_value(term, output, name) if term.kind == 'Function' else None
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
            self.emit(('if N%d:' if index in self.hedged else 'if W%d != 0.0:') % index)
            if output.defuzzifier[0] == 'WeightedSum':
                self.emit('r = S%d' % index, 1)
            else:
                self.emit('r = S%d / W%d if W%d != 0.0 else c_div(S%d, W%d)' % ((index,) * 5), 1)
        else:
            self.emit('if f%d:' % index)
            if output.defuzzifier[0] in INTEGRAL_DEFUZZIFIERS:
                sampling = SampledOutput(output, [self.term(t) for t in output.terms.values()])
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
        self.emit('r%d = r' % index)
        if self.reads_names:
            self.emit('named[%r] = r' % output.name)


class FastPathProgram(EngineProgram):
    """The engine as one generated function of the inputs, for an engine ``compiled.rule_table`` takes:
    ``EngineProgram``'s translation (the same membership expressions, rule degrees, firing test and
    ClipCentroid), without the outputs' memory, and with each rule behind the test of its inputs'
    memberships that it needs to fire (>= 1e-6 under Minimum, != 0 under AlgebraicProduct), nested input
    by input, so that only the rules the inputs activate are computed. ``result``: 'value' (the output)
    or 'levels' (each output term's activation level, None when no rule fired); ``general(*inputs)``
    evaluates a NaN input."""

    def __init__(self, engine, result, general):
        self.result, self.general = result, general
        EngineProgram.__init__(self, engine)

    def _generate(self, clip):
        engine = self.engine
        block, output = engine.blocks[0], engine.outputs[0]
        arguments = ', '.join('x%d' % i for i in range(len(engine.inputs)))
        self.emit('def process(%s):' % arguments, -1)
        self.emit('if %s:' % ' or '.join('x%d != x%d' % (i, i) for i in range(len(engine.inputs))))
        self.emit('return %s(%s)' % (self.constant(self.general), arguments), 1)   # NaN: the general engine
        self._emit_inputs()
        self.reads_names, self.kinds = False, {0: 'clip'}
        rows = []
        for rule in block.rules:
            chain = and_chain(rule.antecedent)
            rows.append(([engine.inputs[i].term_names.index(p.term) for i, p in enumerate(chain)], rule))
        self._emit_memberships({(i, engine.inputs[i].term_names[t]) for row, _ in rows for i, t in enumerate(row)})
        self.emit('L0 = [0.0] * %d' % len(output.terms))
        self.emit('F0 = False')
        self._guard = '%s != 0.0' if block.conjunction == 'AlgebraicProduct' and len(engine.inputs) > 1 else '%s >= EPS'
        self._nest(rows, 0, block)
        if self.result == 'levels':
            self.emit('return L0 if F0 else None')
        else:
            self.emit('return %s(L0) if F0 else %r' % (self.constant(ClipCentroid(output).defuzzify), output.default))

    def _nest(self, rows, level, block):
        """The rules of ``rows`` behind the tests of input ``level``'s memberships and the next inputs'."""
        if level == len(self.engine.inputs):
            for _, rule in rows:
                self._emit_degree(rule, block)
                self._emit_fired(rule, block, 'd >= EPS')
            return
        groups = {}
        for row, rule in rows:
            groups.setdefault(row[level], []).append((row, rule))
        for term, group in sorted(groups.items()):
            self.emit('if %s:' % (self._guard % ('m%d_%d' % (level, term))))
            self.depth += 1
            self._nest(group, level + 1, block)
            self.depth -= 1
