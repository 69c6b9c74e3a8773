"""The term library: fuzzylite 6.0's linguistic terms, from their definitions (pure, no rospy).

One class per FLL term class, with fuzzylite's formulas, tolerant comparisons and order of operations.
``make_term(kind, name, text, variable_names)`` builds one from its FLL parameters (``text``: the numbers
after the class name, or the formula of a ``Function``); ValueError names the problem.

* ``membership(x)``: the terms that depend on x alone (``static``);
* ``value(x, state)``: every term; ``state`` = (input values in order, {variable name: value}), what
  Linear and Function read from the engine;
* ``tsukamoto(w, low, high, state)``: the x at which the membership is w for the monotonic terms (Ramp,
  Sigmoid, SShape, ZShape, Concave), ``value(w)`` for the others, as fuzzylite's Term::tsukamoto;
* ``ieee()``: a twin computing on numpy float64 with C's functions (what C gives where Python raises).

Most membership functions are one Python expression (``EXPRESSION``, of x, the parameters ``PARAMETERS``
and h, the height), fuzzylite's formula with its tolerant comparisons written out (x < a by more than
MACHEPS, ...): each class's ``membership`` is compiled from it, and the general engine inlines it with
the parameters as literals (``inline``), so both compute the same operations, to the bit.
"""
import ast
import bisect
import copy
import math
import operator
import re

import numpy as np

from tutorial_controller.fuzzy.function import Formula
from tutorial_controller.fuzzy.numeric import MACHEPS, as_ieee, c_exp, c_sqrt, is_eq, is_ge, is_le, scale
from tutorial_controller.fuzzy.unparse import unparse

INF = math.inf
# The names a membership EXPRESSION may use besides x, its parameters and h.
PYTHON_NAMES = {'EPS': MACHEPS, 'nan': math.nan, 'inf': math.inf, 'PI': 4.0 * math.atan(1.0), 'exp': c_exp,
                'pow': math.pow, 'sqrt': c_sqrt, 'cos': math.cos, 'log': math.log}
IEEE_NAMES = dict(PYTHON_NAMES, exp=np.exp, pow=np.power, sqrt=np.sqrt, cos=np.cos, log=np.log)
_IDENTIFIER = re.compile(r'[A-Za-z_][A-Za-z0-9_]*')
NAN_TEST = 'nan if x != x else '   # how an EXPRESSION starts that gives NaN for NaN, as fuzzylite's terms


def _compile(expression, parameters, names, arguments='x', lets=()):
    source = 'def method(self, %s):\n    %s, = self._values\n%s    return %s\n' % (
        arguments, ', '.join(parameters + ('h',)), ''.join('    %s = %s\n' % let for let in lets), expression)
    namespace = dict(names)
    exec(compile(source, '<term method>', 'exec'), namespace)   # our own template, no outside text
    return namespace['method']


def memberships_function(terms):
    """``f(x) -> [membership of each term at x]``, the terms' expressions inlined (terms with EXPRESSION)."""
    source = 'def memberships(x):\n    return [%s]\n' % ', '.join(term.inline('x') for term in terms)
    namespace = dict(PYTHON_NAMES)
    exec(compile(source, '<memberships>', 'exec'), namespace)   # made from the terms' own templates
    return namespace['memberships']


_OPERATORS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
              ast.Lt: operator.lt, ast.LtE: operator.le, ast.Gt: operator.gt, ast.GtE: operator.ge,
              ast.Eq: operator.eq, ast.NotEq: operator.ne}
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


def _folded(expression):
    tree = _Fold().visit(ast.parse(expression, mode='eval'))
    return '(%s)' % unparse(tree)


def _substitute(template, names):
    return _IDENTIFIER.sub(lambda m: names.get(m.group(0), m.group(0)), template)


class Term(object):
    """Base: ``name``, ``kind`` (the FLL class name), ``params`` (FLL numbers, height excluded)."""

    static = True        # membership depends on x alone (a Mamdani output can be sampled once)
    monotonic = False
    arity = 0            # required parameters (the optional height follows them)
    EXPRESSION = None    # the membership as one expression of x, PARAMETERS and h (see the module doc)
    TSUKAMOTO = None     # a monotonic term's inverse as one expression of w, low, high and LETS
    LETS = ()            # (name, expression) computed before TSUKAMOTO; MU(v) in them: the membership at v
    PARAMETERS = ()

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if cls.__dict__.get('EXPRESSION'):
            cls.membership = _compile(cls.EXPRESSION, cls.PARAMETERS, PYTHON_NAMES)
            cls._ieee_membership = _compile(cls.EXPRESSION, cls.PARAMETERS, IEEE_NAMES)
        if cls.__dict__.get('TSUKAMOTO'):
            lets, inverse = cls._tsukamoto_source({})
            for flavour, names in (('tsukamoto', PYTHON_NAMES), ('_ieee_tsukamoto', IEEE_NAMES)):
                setattr(cls, flavour, _compile(inverse, cls.PARAMETERS, names, 'w, low, high, state', lets))

    @classmethod
    def _tsukamoto_source(cls, renames):
        """(lets, expression) of the inverse with MU(v) written out; ``renames`` maps names (parameters,
        w, low, high, the lets) to what the caller writes for them."""
        def written(template):
            expanded = re.sub(r'MU\((\w+)\)', lambda m: '(%s)' % _substitute(cls.EXPRESSION, {'x': m.group(1)}),
                              template)
            return _substitute(expanded, renames)
        return [(renames.get(name, name), written(value)) for name, value in cls.LETS], written(cls.TSUKAMOTO)

    def __init__(self, name, params, height=1.0):
        self.name, self.params, self.height = name, tuple(params), float(height)
        self._values = self.params + (self.height,)
        self.setup(*self.params)

    def setup(self, *params):
        pass

    def inline(self, x, number=False):
        """The membership at the variable named ``x`` as a Python expression (parameters as literals), or
        None for a term without EXPRESSION; evaluate it in PYTHON_NAMES. ``number``: x is known not to be
        NaN (the expression's own test of it is left out)."""
        if self.EXPRESSION is None:
            return None
        expression = self.EXPRESSION
        if number and expression.startswith(NAN_TEST):
            expression = expression[len(NAN_TEST):]
        literals = dict(zip(self.PARAMETERS + ('h',), ('(%r)' % float(v) for v in self._values)), x=x)
        return _folded(_substitute(expression, literals))

    def inline_tsukamoto(self, w, low, high, prefix):
        """The inverse at the variable named ``w``: (statements, expression), as ``inline`` (its lets named
        with ``prefix``); None without TSUKAMOTO."""
        if self.TSUKAMOTO is None:
            return None
        literals = dict(zip(self.PARAMETERS + ('h',), ('(%r)' % float(v) for v in self._values)), w=w,
                        low='(%r)' % float(low), high='(%r)' % float(high))
        literals.update((name, prefix + name) for name, _ in self.LETS)
        lets, expression = self._tsukamoto_source(literals)
        return ['%s = %s' % (name, _folded(value)) for name, value in lets], _folded(expression)

    def value(self, x, state):
        return self.membership(x)

    def tsukamoto(self, w, low, high, state):
        return self.value(w, state)

    def ieee(self):
        twin = self.__dict__.get('_twin')
        if twin is None:
            twin = copy.copy(self)
            for key, item in list(vars(twin).items()):
                setattr(twin, key, as_ieee(item))
            if self.EXPRESSION:
                twin.membership = type(self)._ieee_membership.__get__(twin)
            if self.TSUKAMOTO:
                twin.tsukamoto = type(self)._ieee_tsukamoto.__get__(twin)
            twin._make_ieee()
            self._twin = twin
        return twin

    def _make_ieee(self):
        pass

    def fll_parameters(self):
        numbers = list(self.params) + ([self.height] if self.height != 1.0 else [])
        return ' '.join(repr(float(v)) for v in numbers)

    @property
    def kind(self):
        return type(self).__name__


# fuzzylite's tolerant comparisons, written out for an x that is not NaN (the expressions test NaN first):
# x < a: x < a by MACHEPS or more; x <= a: x <= a or within MACHEPS above it; and so on.
def _lt(x, a):
    return '(%s < %s and %s - %s >= EPS)' % (x, a, a, x)


def _gt(x, a):
    return '(%s > %s and %s - %s >= EPS)' % (x, a, x, a)


def _le(x, a):
    return '(%s <= %s or %s - %s < EPS)' % (x, a, x, a)


def _ge(x, a):
    return '(%s >= %s or %s - %s < EPS)' % (x, a, a, x)


def _eq(x, a):
    return '(%s == %s or abs(%s - %s) < EPS)' % (x, a, x, a)


class Triangle(Term):
    arity = 3
    PARAMETERS = ('a', 'b', 'c')
    EXPRESSION = ('nan if x != x else (h * 0.0 if %s or %s else (h * 1.0 if %s else ('
                  '(h * 1.0 if a == -inf else h * (x - a) / (b - a)) if x < b else '
                  '(h * 1.0 if c == inf else h * (c - x) / (c - b)))))') % (_lt('x', 'a'), _gt('x', 'c'), _eq('x', 'b'))

    def setup(self, a, b, c):
        self.a, self.b, self.c = a, b, c


class Trapezoid(Term):
    arity = 4
    PARAMETERS = ('a', 'b', 'c', 'd')
    EXPRESSION = ('nan if x != x else (h * 0.0 if %s or %s else ('
                  '(h * 1.0 if a == -inf else h * ((x - a) / (b - a) if (x - a) / (b - a) < 1.0 else 1.0)) if %s else '
                  '(h * 1.0 if %s else ((h * 1.0 if d == inf else h * (d - x) / (d - c)) if %s else '
                  '(h * 1.0 if d == inf else h * 0.0)))))') % (_lt('x', 'a'), _gt('x', 'd'), _lt('x', 'b'),
                                                               _le('x', 'c'), _lt('x', 'd'))

    def setup(self, a, b, c, d):
        self.a, self.b, self.c, self.d = a, b, c, d


class Rectangle(Term):
    arity = 2
    PARAMETERS = ('a', 'b')
    EXPRESSION = 'nan if x != x else (h * 1.0 if %s and %s else h * 0.0)' % (_ge('x', 'a'), _le('x', 'b'))


class Ramp(Term):
    arity = 2
    monotonic = True
    PARAMETERS = ('a', 'b')   # start, end
    EXPRESSION = ('nan if x != x else (h * 0.0 if %s else ((h * 0.0 if %s else (h * 1.0 if %s else '
                  'h * (x - a) / (b - a))) if a < b else (h * 0.0 if %s else (h * 1.0 if %s else '
                  'h * (a - x) / (a - b)))))') % (_eq('a', 'b'), _le('x', 'a'), _ge('x', 'b'), _ge('x', 'a'),
                                                  _le('x', 'b'))
    TSUKAMOTO = '(b - a) / (1.0 - 0.0) * (w - 0.0) + a'   # Op::scale(w, 0, 1, start, end)


class Gaussian(Term):
    arity = 2
    PARAMETERS = ('a', 'b')   # mean, standard deviation
    EXPRESSION = 'nan if x != x else h * exp((-(x - a) * (x - a)) / (2.0 * b * b))'


class GaussianProduct(Term):
    arity = 4
    PARAMETERS = ('a', 'b', 'c', 'd')   # mean and deviation of the left, then the right half
    EXPRESSION = ('nan if x != x else h * (exp((-(x - a) * (x - a)) / (2.0 * b * b)) if %s else 1.0) * '
                  '(exp((-(x - c) * (x - c)) / (2.0 * d * d)) if %s else 1.0)') % (_lt('x', 'a'), _gt('x', 'c'))


class Bell(Term):
    arity = 3
    PARAMETERS = ('a', 'b', 'c')   # center, width, slope
    EXPRESSION = 'nan if x != x else h * (1.0 / (1.0 + pow(abs((x - a) / b), 2.0 * c)))'


class Sigmoid(Term):
    arity = 2
    monotonic = True
    PARAMETERS = ('a', 'b')   # inflection, slope
    EXPRESSION = 'nan if x != x else h * 1.0 / (1.0 + exp(-b * (x - a)))'
    TSUKAMOTO = ('(high if %s else low) if %s else ((low if %s else high) if %s else a + (log(1.0 / w - 1.0) / -b))'
                 % (_ge('b', '0.0'), _eq('w', '1.0'), _ge('b', '0.0'), _eq('w', '0.0')))


class SigmoidDifference(Term):
    arity = 4
    PARAMETERS = ('a', 'b', 'c', 'd')   # left, rising, falling, right
    EXPRESSION = 'nan if x != x else h * abs(1.0 / (1.0 + exp(-b * (x - a))) - 1.0 / (1.0 + exp(-c * (x - d))))'


class SigmoidProduct(Term):
    arity = 4
    PARAMETERS = ('a', 'b', 'c', 'd')
    EXPRESSION = 'nan if x != x else h * 1.0 / ((1.0 + exp(-b * (x - a))) * (1.0 + exp(-c * (x - d))))'


class SShape(Term):
    arity = 2
    monotonic = True
    PARAMETERS = ('a', 'b')   # start, end
    EXPRESSION = ('nan if x != x else (h * 0.0 if %s else (h * (2.0 * pow((x - a) / (b - a), 2.0)) if %s else '
                  '(h * (1.0 - 2.0 * pow((x - b) / (b - a), 2.0)) if %s else h * 1.0)))') % (
        _le('x', 'a'), _le('x', '0.5 * (a + b)'), _lt('x', 'b'))
    # Of two candidates, the one whose membership is nearer w (a NaN candidate loses): fuzzylite's formulas.
    LETS = (('A', 'a + sqrt(0.5 * w * (b - a) * (b - a))'), ('B', 'b + sqrt(-0.5 * (w - 1.0) * (b - a) * (b - a))'))
    TSUKAMOTO = 'A if abs(w - MU(A)) < abs(w - MU(B)) else B'


class ZShape(Term):
    arity = 2
    monotonic = True
    PARAMETERS = ('a', 'b')
    EXPRESSION = ('nan if x != x else (h * 1.0 if %s else (h * (1.0 - 2.0 * pow((x - a) / (b - a), 2.0)) if %s else '
                  '(h * (2.0 * pow((x - b) / (b - a), 2.0)) if %s else h * 0.0)))') % (
        _le('x', 'a'), _le('x', '0.5 * (a + b)'), _lt('x', 'b'))
    LETS = (('A', 'a + sqrt(-0.5 * (w - 1.0) * (b - a) * (b - a))'), ('B', 'b + sqrt(0.5 * w * (b - a) * (b - a))'))
    TSUKAMOTO = 'A if abs(w - MU(A)) < abs(w - MU(B)) else B'


class PiShape(Term):
    arity = 4
    PARAMETERS = ('a', 'b', 'c', 'd')   # bottom left, top left, top right, bottom right
    EXPRESSION = ('nan if x != x else h * (0.0 if %s else (2.0 * pow((x - a) / (b - a), 2.0) if %s else '
                  '(1.0 - 2.0 * pow((x - b) / (b - a), 2.0) if %s else 1.0))) * (1.0 if %s else '
                  '(1.0 - 2.0 * pow((x - c) / (d - c), 2.0) if %s else (2.0 * pow((x - d) / (d - c), 2.0) if %s '
                  'else 0.0)))') % (_le('x', 'a'), _le('x', '0.5 * (a + b)'), _lt('x', 'b'), _le('x', 'c'),
                                    _le('x', '0.5 * (c + d)'), _lt('x', 'd'))


class Cosine(Term):
    arity = 2
    PARAMETERS = ('a', 'b')   # center, width
    EXPRESSION = ('nan if x != x else (h * 0.0 if %s or %s else h * (0.5 * (1.0 + cos(2.0 / b * PI * (x - a)))))'
                  % (_lt('x', '(a - 0.5 * b)'), _gt('x', '(a + 0.5 * b)')))


class Concave(Term):
    arity = 2
    monotonic = True
    PARAMETERS = ('a', 'b')   # inflection, end
    EXPRESSION = ('nan if x != x else ((h * (b - a) / (2.0 * b - a - x) if %s else h * 1.0) if %s else '
                  '(h * (a - b) / (a - 2.0 * b + x) if %s else h * 1.0))') % (_lt('x', 'b'), _le('a', 'b'),
                                                                               _gt('x', 'b'))
    TSUKAMOTO = '(a - b) / MU(w) + 2.0 * b - a'


class Spike(Term):
    arity = 2
    PARAMETERS = ('a', 'b')   # center, width
    EXPRESSION = 'nan if x != x else h * exp(-abs(10.0 / b * (x - a)))'


class Discrete(Term):
    """Pairs x y ... (x ascending), linearly interpolated; flat beyond the first and last."""

    def setup(self, *values):
        self.xs, self.ys = list(values[0::2]), list(values[1::2])

    def membership(self, x):
        if x != x:
            return math.nan
        xs, ys = self.xs, self.ys
        if is_le(x, xs[0]):
            return self.height * ys[0]
        if is_ge(x, xs[-1]):
            return self.height * ys[-1]
        lower = bisect.bisect_left(xs, x)
        if is_eq(x, xs[lower]):
            return self.height * ys[lower]
        upper = bisect.bisect_right(xs, x)
        return self.height * scale(x, xs[lower - 1], xs[upper], ys[lower - 1], ys[upper])


class Constant(Term):
    arity = 1
    PARAMETERS = ('a',)
    EXPRESSION = 'a'

    def fll_parameters(self):
        return repr(float(self.params[0]))


class Linear(Term):
    """c1*input1 + ... + cn*inputn (+ c0 when one more coefficient than inputs)."""

    static = False

    def membership(self, x):
        raise TypeError('Linear term %r reads the engine: use value(x, state)' % self.name)

    def value(self, x, state):
        inputs = state[0]
        coefficients = self.params
        result = 0.0
        for coefficient, value in zip(coefficients, inputs):
            result += coefficient * value
        if len(coefficients) > len(inputs):
            result += coefficients[-1]
        return result

    def fll_parameters(self):
        return ' '.join(repr(float(v)) for v in self.params)


class Function(Term):
    """A formula of x and the engine's variables (``function.Formula``)."""

    static = False

    def __init__(self, name, formula, variable_names):
        self.name, self.params, self.height = name, (), 1.0
        self.formula = Formula(formula, set(variable_names) | {'x'})
        self._evaluate = self.formula.fast

    def _make_ieee(self):
        self._evaluate = self.formula.ieee

    def inline_value(self, x, values, constant):
        """value(x, state) as an expression (``function.Formula.inline``): ``values`` names state[1]."""
        return self.formula.inline(x, values, constant)

    def membership(self, x):
        raise TypeError('Function term %r reads the engine: use value(x, state)' % self.name)

    def value(self, x, state):
        variables = state[1]   # the engine's {name: value}; x set last, as fuzzylite sets it
        variables['x'] = x
        return self._evaluate(variables)

    def fll_parameters(self):
        return self.formula.text


TAKAGI_SUGENO = (Constant, Linear, Function)
TERM_CLASSES = {cls.__name__: cls for cls in (
    Triangle, Trapezoid, Rectangle, Ramp, Gaussian, GaussianProduct, Bell, Sigmoid, SigmoidDifference,
    SigmoidProduct, SShape, ZShape, PiShape, Cosine, Concave, Spike, Discrete, Constant, Linear, Function)}


def make_term(kind, name, text, variable_names):
    """The term ``kind`` named ``name`` from its FLL parameter text; ValueError says what is wrong.
    ``variable_names``: the variables a Function may read (those defined before its variable)."""
    cls = TERM_CLASSES.get(kind)
    if cls is None:
        raise ValueError('term class %r is not supported (supported: %s)' % (kind, ', '.join(sorted(TERM_CLASSES))))
    if cls is Function:
        return Function(name, text.strip(), variable_names)
    try:
        values = [float(v) for v in text.split()]
    except ValueError:
        raise ValueError('term %s %s: parameters must be numbers, got %r' % (name, kind, text))
    if not all(math.isfinite(v) for v in values) and cls is not Triangle and cls is not Trapezoid:
        raise ValueError('term %s %s: parameters must be finite, got %r' % (name, kind, text))
    if cls is Discrete:
        if len(values) < 2:
            raise ValueError('term %s Discrete: needs pairs x y, got %r' % (name, text))
        height = values.pop() if len(values) % 2 else 1.0
        if any(b < a for a, b in zip(values[0::2], values[2::2])):
            raise ValueError('term %s Discrete: x values must be ascending, got %r' % (name, text))
        return Discrete(name, values, height)
    if cls is Linear:
        return Linear(name, values)
    if cls is Constant:
        if len(values) != 1:
            raise ValueError('term %s Constant: takes 1 value, got %d' % (name, len(values)))
        return Constant(name, values)
    if len(values) not in (cls.arity, cls.arity + 1):
        raise ValueError('term %s %s: takes %d parameters (and an optional height), got %d'
                         % (name, kind, cls.arity, len(values)))
    if not all(math.isfinite(v) for v in values[cls.arity:]):
        raise ValueError('term %s %s: the height must be finite, got %r' % (name, kind, text))
    height = values[cls.arity] if len(values) > cls.arity else 1.0
    return cls(name, values[:cls.arity], height)
