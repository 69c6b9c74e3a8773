"""fuzzylite's extended terms: the smooth bells and humps (Bell, Cosine, Gaussian, GaussianProduct, PiShape,
SigmoidDifference, SigmoidProduct, Spike) (pure, no rospy)."""
from tutorial_controller.fuzzy.terms.base import Term, at_most, greater, less, square


class Bell(Term):
    arity = 3
    PARAMETERS = ('a', 'b', 'c')   # center, width, slope
    EXPRESSION = 'nan if x != x else h * (1.0 / (1.0 + pow(abs((x - a) / b), 2.0 * c)))'


class Cosine(Term):
    arity = 2
    PARAMETERS = ('a', 'b')   # center, width
    EXPRESSION = ('nan if x != x else (h * 0.0 if %s or %s else h * (0.5 * (1.0 + cos(2.0 / b * PI * (x - a)))))'
                  % (less('x', '(a - 0.5 * b)'), greater('x', '(a + 0.5 * b)')))


class Gaussian(Term):
    arity = 2
    PARAMETERS = ('a', 'b')   # mean, standard deviation
    EXPRESSION = 'nan if x != x else h * exp((-(x - a) * (x - a)) / (2.0 * b * b))'


class GaussianProduct(Term):
    arity = 4
    PARAMETERS = ('a', 'b', 'c', 'd')   # mean and deviation of the left, then the right half
    EXPRESSION = ('nan if x != x else h * (exp((-(x - a) * (x - a)) / (2.0 * b * b)) if %s else 1.0) * '
                  '(exp((-(x - c) * (x - c)) / (2.0 * d * d)) if %s else 1.0)') % (less('x', 'a'), greater('x', 'c'))


class PiShape(Term):
    arity = 4
    PARAMETERS = ('a', 'b', 'c', 'd')   # bottom left, top left, top right, bottom right
    EXPRESSION = ('nan if x != x else h * (0.0 if %s else (2.0 * %s if %s else '
                  '(1.0 - 2.0 * %s if %s else 1.0))) * (1.0 if %s else '
                  '(1.0 - 2.0 * %s if %s else (2.0 * %s if %s '
                  'else 0.0)))') % (at_most('x', 'a'), square('(x - a) / (b - a)'), at_most('x', '0.5 * (a + b)'),
                                    square('(x - b) / (b - a)'), less('x', 'b'), at_most('x', 'c'),
                                    square('(x - c) / (d - c)'), at_most('x', '0.5 * (c + d)'),
                                    square('(x - d) / (d - c)'), less('x', 'd'))


class SigmoidDifference(Term):
    arity = 4
    PARAMETERS = ('a', 'b', 'c', 'd')   # left, rising, falling, right
    EXPRESSION = 'nan if x != x else h * abs(1.0 / (1.0 + exp(-b * (x - a))) - 1.0 / (1.0 + exp(-c * (x - d))))'


class SigmoidProduct(Term):
    arity = 4
    PARAMETERS = ('a', 'b', 'c', 'd')
    EXPRESSION = 'nan if x != x else h * 1.0 / ((1.0 + exp(-b * (x - a))) * (1.0 + exp(-c * (x - d))))'


class Spike(Term):
    arity = 2
    PARAMETERS = ('a', 'b')   # center, width
    EXPRESSION = 'nan if x != x else h * exp(-abs(10.0 / b * (x - a)))'
