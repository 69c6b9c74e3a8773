"""fuzzylite's basic terms: Triangle, Trapezoid, Rectangle and Discrete (pure, no rospy)."""
import bisect
import math

from tutorial_controller.fuzzy.numeric import is_eq, is_ge, is_le, scale
from tutorial_controller.fuzzy.terms.base import Term, at_least, at_most, equal, greater, less


class Triangle(Term):
    arity = 3
    PARAMETERS = ('a', 'b', 'c')
    EXPRESSION = ('nan if x != x else (h * 0.0 if %s or %s else (h * 1.0 if %s else ('
                  '(h * 1.0 if a == -inf else h * (x - a) / (b - a)) if x < b else '
                  '(h * 1.0 if c == inf else h * (c - x) / (c - b)))))') % (less('x', 'a'), greater('x', 'c'),
                                                                               equal('x', 'b'))

    def setup(self, a, b, c):
        self.a, self.b, self.c = a, b, c


class Trapezoid(Term):
    arity = 4
    PARAMETERS = ('a', 'b', 'c', 'd')
    EXPRESSION = ('nan if x != x else (h * 0.0 if %s or %s else ('
                  '(h * 1.0 if a == -inf else h * ((x - a) / (b - a) if (x - a) / (b - a) < 1.0 else 1.0)) if %s else '
                  '(h * 1.0 if %s else ((h * 1.0 if d == inf else h * (d - x) / (d - c)) if %s else '
                  '(h * 1.0 if d == inf else h * 0.0)))))') % (less('x', 'a'), greater('x', 'd'), less('x', 'b'),
                                                               at_most('x', 'c'), less('x', 'd'))

    def setup(self, a, b, c, d):
        self.a, self.b, self.c, self.d = a, b, c, d


class Rectangle(Term):
    arity = 2
    PARAMETERS = ('a', 'b')
    EXPRESSION = 'nan if x != x else (h * 1.0 if %s and %s else h * 0.0)' % (at_least('x', 'a'), at_most('x', 'b'))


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
