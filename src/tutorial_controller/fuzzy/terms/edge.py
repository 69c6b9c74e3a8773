"""fuzzylite's edge terms: the shapes that rise or fall once (Binary, Concave, Ramp, Sigmoid, SShape,
ZShape); all but Binary are monotonic and have a Tsukamoto inverse (``TSUKAMOTO``) (pure, no rospy)."""
from tutorial_controller.fuzzy.terms.base import Term, at_least, at_most, equal, greater, less, square


class Binary(Term):
    """h from ``a`` (start) on in the direction of ``b`` (above a: rightwards; below: leftwards), else 0."""

    arity = 2
    PARAMETERS = ('a', 'b')   # start, direction
    EXPRESSION = ('nan if x != x else (h * 1.0 if b > a and %s else (h * 1.0 if b < a and %s else h * 0.0))'
                  % (at_least('x', 'a'), at_most('x', 'a')))


class Concave(Term):
    arity = 2
    monotonic = True
    PARAMETERS = ('a', 'b')   # inflection, end
    EXPRESSION = ('nan if x != x else ((h * (b - a) / (2.0 * b - a - x) if %s else h * 1.0) if %s else '
                  '(h * (a - b) / (a - 2.0 * b + x) if %s else h * 1.0))') % (less('x', 'b'), at_most('a', 'b'),
                                                                               greater('x', 'b'))
    TSUKAMOTO = '(a - b) / MU(w) + 2.0 * b - a'


class Ramp(Term):
    arity = 2
    monotonic = True
    PARAMETERS = ('a', 'b')   # start, end
    EXPRESSION = ('nan if x != x else (h * 0.0 if %s else ((h * 0.0 if %s else (h * 1.0 if %s else '
                  'h * (x - a) / (b - a))) if a < b else (h * 0.0 if %s else (h * 1.0 if %s else '
                  'h * (a - x) / (a - b)))))') % (equal('a', 'b'), at_most('x', 'a'), at_least('x', 'b'),
                                                  at_least('x', 'a'), at_most('x', 'b'))
    TSUKAMOTO = '(b - a) / (1.0 - 0.0) * (w - 0.0) + a'   # Op::scale(w, 0, 1, start, end)


class Sigmoid(Term):
    arity = 2
    monotonic = True
    PARAMETERS = ('a', 'b')   # inflection, slope
    EXPRESSION = 'nan if x != x else h * 1.0 / (1.0 + exp(-b * (x - a)))'
    TSUKAMOTO = ('(high if %s else low) if %s else ((low if %s else high) if %s else a + (log(1.0 / w - 1.0) / -b))'
                 % (at_least('b', '0.0'), equal('w', '1.0'), at_least('b', '0.0'), equal('w', '0.0')))


class SShape(Term):
    arity = 2
    monotonic = True
    PARAMETERS = ('a', 'b')   # start, end
    EXPRESSION = ('nan if x != x else (h * 0.0 if %s else (h * (2.0 * %s) if %s else '
                  '(h * (1.0 - 2.0 * %s) if %s else h * 1.0)))') % (
        at_most('x', 'a'), square('(x - a) / (b - a)'), at_most('x', '0.5 * (a + b)'), square('(x - b) / (b - a)'),
        less('x', 'b'))
    # Of two candidates, the one whose membership is nearer w (a NaN candidate loses): fuzzylite's formulas.
    LETS = (('A', 'a + sqrt(0.5 * w * (b - a) * (b - a))'), ('B', 'b + sqrt(-0.5 * (w - 1.0) * (b - a) * (b - a))'))
    TSUKAMOTO = 'A if abs(w - MU(A)) < abs(w - MU(B)) else B'


class ZShape(Term):
    arity = 2
    monotonic = True
    PARAMETERS = ('a', 'b')
    EXPRESSION = ('nan if x != x else (h * 1.0 if %s else (h * (1.0 - 2.0 * %s) if %s else '
                  '(h * (2.0 * %s) if %s else h * 0.0)))') % (
        at_most('x', 'a'), square('(x - a) / (b - a)'), at_most('x', '0.5 * (a + b)'), square('(x - b) / (b - a)'),
        less('x', 'b'))
    LETS = (('A', 'a + sqrt(-0.5 * (w - 1.0) * (b - a) * (b - a))'), ('B', 'b + sqrt(0.5 * w * (b - a) * (b - a))'))
    TSUKAMOTO = 'A if abs(w - MU(A)) < abs(w - MU(B)) else B'
