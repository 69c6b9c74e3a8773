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
"""
import bisect
import copy
import math

from tutorial_controller.fuzzy.function import Formula
from tutorial_controller.fuzzy.numeric import IeeeMath, PythonMath, as_ieee, is_eq, is_ge, is_gt, is_le, is_lt, scale

INF = math.inf


class Term(object):
    """Base: ``name``, ``kind`` (the FLL class name), ``params`` (FLL numbers, height excluded)."""

    static = True        # membership depends on x alone (a Mamdani output can be sampled once)
    monotonic = False
    arity = 0            # required parameters (the optional height follows them)
    M = PythonMath

    def __init__(self, name, params, height=1.0):
        self.name, self.params, self.height = name, tuple(params), float(height)
        self.setup(*self.params)

    def setup(self, *params):
        pass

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
            twin.M = IeeeMath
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


class Triangle(Term):
    arity = 3

    def setup(self, a, b, c):
        self.a, self.b, self.c = a, b, c

    def membership(self, x):
        a, b, c = self.a, self.b, self.c
        if is_lt(x, a) or is_gt(x, c):
            return self.height * 0.0
        if is_eq(x, b):
            return self.height * 1.0
        if is_lt(x, b):
            return self.height * 1.0 if a == -INF else self.height * (x - a) / (b - a)
        return self.height * 1.0 if c == INF else self.height * (c - x) / (c - b)


class Trapezoid(Term):
    arity = 4

    def setup(self, a, b, c, d):
        self.a, self.b, self.c, self.d = a, b, c, d

    def membership(self, x):
        a, b, c, d = self.a, self.b, self.c, self.d
        if is_lt(x, a) or is_gt(x, d):
            return self.height * 0.0
        if is_lt(x, b):
            if a == -INF:
                return self.height * 1.0
            rising = (x - a) / (b - a)
            return self.height * (rising if rising < 1.0 else 1.0)
        if is_le(x, c):
            return self.height * 1.0
        if is_lt(x, d):
            return self.height * 1.0 if d == INF else self.height * (d - x) / (d - c)
        return self.height * 1.0 if d == INF else self.height * 0.0


class Rectangle(Term):
    arity = 2

    def membership(self, x):
        start, end = self.params
        return self.height * 1.0 if is_ge(x, start) and is_le(x, end) else self.height * 0.0


class Ramp(Term):
    arity = 2
    monotonic = True

    def membership(self, x):
        start, end = self.params
        if is_eq(start, end):
            return self.height * 0.0
        if is_lt(start, end):
            if is_le(x, start):
                return self.height * 0.0
            if is_ge(x, end):
                return self.height * 1.0
            return self.height * (x - start) / (end - start)
        if is_ge(x, start):
            return self.height * 0.0
        if is_le(x, end):
            return self.height * 1.0
        return self.height * (start - x) / (start - end)

    def tsukamoto(self, w, low, high, state):
        start, end = self.params
        return scale(w, 0.0, 1.0, start, end)


class Gaussian(Term):
    arity = 2

    def membership(self, x):
        mean, sd = self.params
        return self.height * self.M.exp((-(x - mean) * (x - mean)) / (2.0 * sd * sd))


class GaussianProduct(Term):
    arity = 4

    def membership(self, x):
        mean_a, sd_a, mean_b, sd_b = self.params
        a = b = 1.0
        if is_lt(x, mean_a):
            a = self.M.exp((-(x - mean_a) * (x - mean_a)) / (2.0 * sd_a * sd_a))
        if is_gt(x, mean_b):
            b = self.M.exp((-(x - mean_b) * (x - mean_b)) / (2.0 * sd_b * sd_b))
        return self.height * a * b


class Bell(Term):
    arity = 3

    def membership(self, x):
        center, width, slope = self.params
        return self.height * (1.0 / (1.0 + self.M.pow(abs((x - center) / width), 2.0 * slope)))


class Sigmoid(Term):
    arity = 2
    monotonic = True

    def membership(self, x):
        inflection, slope = self.params
        return self.height * 1.0 / (1.0 + self.M.exp(-slope * (x - inflection)))

    def tsukamoto(self, w, low, high, state):
        inflection, slope = self.params
        if is_eq(w, 1.0):
            return high if is_ge(slope, 0.0) else low
        if is_eq(w, 0.0):
            return low if is_ge(slope, 0.0) else high
        return inflection + (self.M.log(1.0 / w - 1.0) / -slope)


class SigmoidDifference(Term):
    arity = 4

    def membership(self, x):
        left, rising, falling, right = self.params
        a = 1.0 / (1.0 + self.M.exp(-rising * (x - left)))
        b = 1.0 / (1.0 + self.M.exp(-falling * (x - right)))
        return self.height * abs(a - b)


class SigmoidProduct(Term):
    arity = 4

    def membership(self, x):
        left, rising, falling, right = self.params
        a = 1.0 + self.M.exp(-rising * (x - left))
        b = 1.0 + self.M.exp(-falling * (x - right))
        return self.height * 1.0 / (a * b)


class SShape(Term):
    arity = 2
    monotonic = True

    def membership(self, x):
        start, end = self.params
        if is_le(x, start):
            return self.height * 0.0
        if is_le(x, 0.5 * (start + end)):
            return self.height * (2.0 * self.M.pow((x - start) / (end - start), 2.0))
        if is_lt(x, end):
            return self.height * (1.0 - 2.0 * self.M.pow((x - end) / (end - start), 2.0))
        return self.height * 1.0

    def tsukamoto(self, w, low, high, state):
        """Of two candidates, the one whose membership is nearer w (a NaN candidate loses)."""
        start, end = self.params
        difference = end - start
        a = start + self.M.sqrt(0.5 * w * difference * difference)
        b = end + self.M.sqrt(-0.5 * (w - 1.0) * difference * difference)
        return a if abs(w - self.membership(a)) < abs(w - self.membership(b)) else b


class ZShape(Term):
    arity = 2
    monotonic = True

    def membership(self, x):
        start, end = self.params
        if is_le(x, start):
            return self.height * 1.0
        if is_le(x, 0.5 * (start + end)):
            return self.height * (1.0 - 2.0 * self.M.pow((x - start) / (end - start), 2.0))
        if is_lt(x, end):
            return self.height * (2.0 * self.M.pow((x - end) / (end - start), 2.0))
        return self.height * 0.0

    def tsukamoto(self, w, low, high, state):
        start, end = self.params
        difference = end - start
        a = start + self.M.sqrt(-0.5 * (w - 1.0) * difference * difference)
        b = end + self.M.sqrt(0.5 * w * difference * difference)
        return a if abs(w - self.membership(a)) < abs(w - self.membership(b)) else b


class PiShape(Term):
    arity = 4

    def membership(self, x):
        bottom_left, top_left, top_right, bottom_right = self.params
        pow = self.M.pow
        if is_le(x, bottom_left):
            s = 0.0
        elif is_le(x, 0.5 * (bottom_left + top_left)):
            s = 2.0 * pow((x - bottom_left) / (top_left - bottom_left), 2.0)
        elif is_lt(x, top_left):
            s = 1.0 - 2.0 * pow((x - top_left) / (top_left - bottom_left), 2.0)
        else:
            s = 1.0
        if is_le(x, top_right):
            z = 1.0
        elif is_le(x, 0.5 * (top_right + bottom_right)):
            z = 1.0 - 2.0 * pow((x - top_right) / (bottom_right - top_right), 2.0)
        elif is_lt(x, bottom_right):
            z = 2.0 * pow((x - bottom_right) / (bottom_right - top_right), 2.0)
        else:
            z = 0.0
        return self.height * s * z


class Cosine(Term):
    arity = 2

    def membership(self, x):
        center, width = self.params
        if is_lt(x, center - 0.5 * width) or is_gt(x, center + 0.5 * width):
            return self.height * 0.0
        pi = 4.0 * math.atan(1.0)
        return self.height * (0.5 * (1.0 + self.M.cos(2.0 / width * pi * (x - center))))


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
        return self.height * 1.0

    def tsukamoto(self, w, low, high, state):
        inflection, end = self.params
        return (inflection - end) / self.membership(w) + 2.0 * end - inflection


class Spike(Term):
    arity = 2

    def membership(self, x):
        center, width = self.params
        return self.height * self.M.exp(-abs(10.0 / width * (x - center)))


class Discrete(Term):
    """Pairs x y ... (x ascending), linearly interpolated; flat beyond the first and last."""

    def setup(self, *values):
        self.xs, self.ys = list(values[0::2]), list(values[1::2])

    def membership(self, x):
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

    def membership(self, x):
        return self.params[0]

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

    def membership(self, x):
        raise TypeError('Function term %r reads the engine: use value(x, state)' % self.name)

    def value(self, x, state):
        variables = dict(state[1])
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
