"""fuzzylite 6.0's linguistic terms, reimplemented from their definitions (pure, no rospy).

``make_term(kind, name, values, function_names)`` builds one term from its FLL parameters (``values`` are
the numbers after the class name; ``Function`` takes its formula text instead); it raises ValueError
naming the problem. A term answers ``membership(x)``; the Takagi-Sugeno terms (Constant, Linear,
Function) depend on the engine's variable values, so every term also answers ``value(x, state)`` with
``state`` = (input values in order, {variable name: value}). The monotonic terms (Ramp, Sigmoid, SShape,
ZShape, Concave) answer ``tsukamoto(w, low, high)``: the x at which the membership is w, as fuzzylite's
WeightedDefuzzifier computes it.

``Function`` formulas go through ``fl_expression`` (a small parser, never Python's eval).
"""
import bisect
import math

from tutorial_controller.fuzzy import fl_expression
from tutorial_controller.fuzzy.fl_ops import is_eq, is_ge, is_gt, is_le, is_lt, scale


class Term(object):
    """Base: ``name``, ``kind`` (the FLL class name), ``params`` (FLL numbers, height excluded)."""

    static = True        # membership depends on x alone (so a Mamdani output can be sampled once)
    monotonic = False
    takagi_sugeno = False
    arity = 0            # required parameters (the optional height follows them)

    def __init__(self, name, params, height=1.0):
        self.name, self.params, self.height = name, tuple(params), float(height)
        self.setup(*self.params)

    def setup(self, *params):
        pass

    def value(self, x, state):
        return self.membership(x)

    def fll_parameters(self):
        numbers = list(self.params) + ([self.height] if self.height != 1.0 else [])
        return ' '.join(repr(float(v)) for v in numbers)

    @property
    def kind(self):
        return type(self).__name__


class Triangle(Term):
    arity = 3

    def setup(self, a, b, c):
        self.a, self.b, self.c = a, b, c

    def membership(self, x):
        a, b, c = self.a, self.b, self.c
        if is_lt(x, a) or is_gt(x, c):
            return 0.0
        if is_eq(x, b):
            return self.height
        if is_lt(x, b):
            return self.height if a == -math.inf else self.height * (x - a) / (b - a)
        return self.height if c == math.inf else self.height * (c - x) / (c - b)


class Trapezoid(Term):
    arity = 4

    def setup(self, a, b, c, d):
        self.a, self.b, self.c, self.d = a, b, c, d

    def membership(self, x):
        a, b, c, d = self.a, self.b, self.c, self.d
        if is_lt(x, a) or is_gt(x, d):
            return 0.0
        if is_lt(x, b):
            return self.height if a == -math.inf else self.height * min(1.0, (x - a) / (b - a))
        if is_le(x, c):
            return self.height
        if is_lt(x, d):
            return self.height if d == math.inf else self.height * (d - x) / (d - c)
        return self.height if d == math.inf else 0.0


class Rectangle(Term):
    arity = 2

    def membership(self, x):
        start, end = self.params
        return self.height if is_ge(x, start) and is_le(x, end) else 0.0


class Ramp(Term):
    arity = 2
    monotonic = True

    def membership(self, x):
        start, end = self.params
        if is_eq(start, end):
            return 0.0
        if is_lt(start, end):
            if is_le(x, start):
                return 0.0
            if is_ge(x, end):
                return self.height
            return self.height * (x - start) / (end - start)
        if is_ge(x, start):
            return 0.0
        if is_le(x, end):
            return self.height
        return self.height * (start - x) / (start - end)

    def tsukamoto(self, w, low, high):
        start, end = self.params
        return scale(w, 0.0, 1.0, start, end)


class Gaussian(Term):
    arity = 2

    def membership(self, x):
        mean, sd = self.params
        return self.height * math.exp(-(x - mean) * (x - mean) / (2.0 * sd * sd))


class GaussianProduct(Term):
    arity = 4

    def membership(self, x):
        mean_a, sd_a, mean_b, sd_b = self.params
        a = math.exp(-(x - mean_a) * (x - mean_a) / (2.0 * sd_a * sd_a)) if is_lt(x, mean_a) else 1.0
        b = math.exp(-(x - mean_b) * (x - mean_b) / (2.0 * sd_b * sd_b)) if is_gt(x, mean_b) else 1.0
        return self.height * a * b


class Bell(Term):
    arity = 3

    def membership(self, x):
        center, width, slope = self.params
        return self.height * 1.0 / (1.0 + math.pow(abs((x - center) / width), 2.0 * slope))


def _logistic(slope, x, inflection):
    exponent = -slope * (x - inflection)
    return 0.0 if exponent > 700.0 else 1.0 / (1.0 + math.exp(exponent))


class Sigmoid(Term):
    arity = 2
    monotonic = True

    def membership(self, x):
        inflection, slope = self.params
        return self.height * _logistic(slope, x, inflection)

    def tsukamoto(self, w, low, high):
        inflection, slope = self.params
        if is_eq(w, 1.0):
            return high if is_ge(slope, 0.0) else low
        if is_eq(w, 0.0):
            return low if is_ge(slope, 0.0) else high
        return inflection + math.log(1.0 / w - 1.0) / -slope


class SigmoidDifference(Term):
    arity = 4

    def membership(self, x):
        left, rising, falling, right = self.params
        return self.height * abs(_logistic(rising, x, left) - _logistic(falling, x, right))


class SigmoidProduct(Term):
    arity = 4

    def membership(self, x):
        left, rising, falling, right = self.params
        return self.height * _logistic(rising, x, left) * _logistic(falling, x, right)


def _s_curve(x, start, end):
    """Octave's smf between start and end (0 before, 1 after)."""
    if is_le(x, start):
        return 0.0
    if is_le(x, 0.5 * (start + end)):
        return 2.0 * ((x - start) / (end - start)) ** 2
    if is_lt(x, end):
        return 1.0 - 2.0 * ((x - end) / (end - start)) ** 2
    return 1.0


def _z_curve(x, start, end):
    if is_le(x, start):
        return 1.0
    if is_le(x, 0.5 * (start + end)):
        return 1.0 - 2.0 * ((x - start) / (end - start)) ** 2
    if is_lt(x, end):
        return 2.0 * ((x - end) / (end - start)) ** 2
    return 0.0


class _SZShape(Term):
    """SShape and ZShape: Octave's smf/zmf curves and fuzzylite's inverse of them (Tsukamoto)."""

    arity = 2
    monotonic = True
    rising = True

    def membership(self, x):
        return self.height * (_s_curve if self.rising else _z_curve)(x, *self.params)

    def tsukamoto(self, w, low, high):
        """Of two candidates, the one whose membership is nearer w (fuzzylite's formulas)."""
        start, end = self.params
        difference = end - start
        lower = math.sqrt(w * difference * difference / 2.0)
        upper = math.sqrt(max(0.0, difference * difference * (w - 1.0) / -2.0))
        a, b = (start + lower, end + upper) if self.rising else (start + upper, end + lower)
        return a if abs(w - self.membership(a)) < abs(w - self.membership(b)) else b


class SShape(_SZShape):
    rising = True


class ZShape(_SZShape):
    rising = False


class PiShape(Term):
    arity = 4

    def membership(self, x):
        bottom_left, top_left, top_right, bottom_right = self.params
        return self.height * _s_curve(x, bottom_left, top_left) * _z_curve(x, top_right, bottom_right)


class Cosine(Term):
    arity = 2

    def membership(self, x):
        center, width = self.params
        if is_lt(x, center - 0.5 * width) or is_gt(x, center + 0.5 * width):
            return 0.0
        return self.height * 0.5 * (1.0 + math.cos(2.0 / width * math.pi * (x - center)))


class Concave(Term):
    arity = 2
    monotonic = True

    def membership(self, x):
        inflection, end = self.params
        if is_le(inflection, end):
            if is_lt(x, end):
                return self.height * (end - inflection) / (2.0 * end - inflection - x)
        elif is_gt(x, end):
            return self.height * (inflection - end) / (inflection - 2.0 * end + x)
        return self.height

    def tsukamoto(self, w, low, high):
        inflection, end = self.params
        return (inflection - end) / self.membership(w) + 2.0 * end - inflection


class Spike(Term):
    arity = 2

    def membership(self, x):
        center, width = self.params
        return self.height * math.exp(-abs(10.0 / width * (x - center)))


class Discrete(Term):
    """Pairs x y ... (x ascending), linearly interpolated; flat beyond the first and last."""

    def setup(self, *values):
        self.xs, self.ys = list(values[0::2]), list(values[1::2])

    def membership(self, x):
        xs, ys = self.xs, self.ys
        if len(xs) == 1:
            return self.height * ys[0]
        if is_le(x, xs[0]):
            return self.height * ys[0]
        if is_ge(x, xs[-1]):
            return self.height * ys[-1]
        upper = bisect.bisect_left(xs, x)
        if is_eq(x, xs[upper]):
            return self.height * ys[upper]
        return self.height * scale(x, xs[upper - 1], xs[upper], ys[upper - 1], ys[upper])


class Constant(Term):
    arity = 1
    takagi_sugeno = True

    def membership(self, x):
        return self.params[0]

    def fll_parameters(self):
        return repr(float(self.params[0]))


class Linear(Term):
    """c1*input1 + ... + cn*inputn (+ c0 when one more coefficient than inputs)."""

    takagi_sugeno = True
    static = False

    def membership(self, x):
        raise ValueError('Linear term %r needs the engine: use value(x, state)' % self.name)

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
    """A formula of x and the engine's variables (fl_expression's grammar)."""

    takagi_sugeno = True
    static = False

    def __init__(self, name, formula, variable_names):
        self.name, self.params, self.height = name, (), 1.0
        self.formula = formula
        self.expression = fl_expression.parse(formula, set(variable_names) | {'x'})

    def membership(self, x):
        raise ValueError('Function term %r needs the engine: use value(x, state)' % self.name)

    def value(self, x, state):
        variables = dict(state[1])
        variables['x'] = x
        return self.expression(variables)

    def fll_parameters(self):
        return self.formula


TERM_CLASSES = {cls.__name__: cls for cls in (
    Triangle, Trapezoid, Rectangle, Ramp, Gaussian, GaussianProduct, Bell, Sigmoid, SigmoidDifference,
    SigmoidProduct, SShape, ZShape, PiShape, Cosine, Concave, Spike, Discrete, Constant, Linear, Function)}


def make_term(kind, name, text, variable_names):
    """The term ``kind`` named ``name`` from its FLL parameter text; ValueError says what is wrong."""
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
    height = values[cls.arity] if len(values) > cls.arity else 1.0
    return cls(name, values[:cls.arity], height)
