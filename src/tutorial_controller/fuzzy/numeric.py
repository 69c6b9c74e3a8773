"""fuzzylite's arithmetic: its tolerant comparisons and C's floating-point semantics (pure, no rospy).

fuzzylite compares with an absolute tolerance ``MACHEPS`` = 1e-6: two values within it are equal, and
"less than" means "less and not equal". Its ``min``/``max`` skip NaN. C gives NaN or inf where Python
raises (``sqrt(-1)``, ``1 / 0``, ``exp(1000)``): the evaluator runs on Python floats and, when any step
raises, runs the same step again on numpy float64 scalars under ``IEEE`` (``as_ieee`` converts a value),
which compute what C computes. So an evaluation never raises and returns what fuzzylite returns.
"""
import math
import re

import numpy as np

MACHEPS = 1e-6
NAN = math.nan
INF = math.inf
ARITHMETIC_ERRORS = (ArithmeticError, ValueError)   # what Python raises where C gives NaN or inf
_C_NUMBER = re.compile(r'^\s*[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$')


def IEEE():
    """A context of numpy float64 arithmetic without warnings: C's results."""
    return np.errstate(all='ignore')


def is_eq(a, b):
    return a == b or abs(a - b) < MACHEPS or (a != a and b != b)


def is_lt(a, b):
    return not is_eq(a, b) and a < b


def is_le(a, b):
    return is_eq(a, b) or a < b


def is_gt(a, b):
    return not is_eq(a, b) and a > b


def is_ge(a, b):
    return is_eq(a, b) or a > b


def fl_min(a, b):
    """fuzzylite's Op::min: NaN is skipped."""
    if a != a:
        return b
    if b != b:
        return a
    return a if a < b else b


def fl_max(a, b):
    if a != a:
        return b
    if b != b:
        return a
    return a if a > b else b


def bound(x, low, high):
    """Op::bound (plain comparisons; NaN stays NaN)."""
    if x > high:
        return high
    if x < low:
        return low
    return x


def scale(x, from_min, from_max, to_min, to_max):
    """Op::scale: x mapped linearly from [from_min, from_max] to [to_min, to_max]."""
    return (to_max - to_min) / (from_max - from_min) * (x - from_min) + to_min


def c_div(a, b):
    """a / b as C divides doubles."""
    if b == 0.0 or a != a or b != b:
        with IEEE():
            return float(np.float64(a) / np.float64(b))
    return a / b


def c_sqrt(x):
    return math.sqrt(x) if x >= 0.0 else (NAN if x == x else x)


def c_exp(x):
    return math.exp(x) if x < 709.0 else (INF if x == x else x)


def as_ieee(value):
    """A float (or a tuple or list of floats) as numpy float64, for the IEEE rerun."""
    if isinstance(value, float):
        return np.float64(value)
    if isinstance(value, tuple):
        return tuple(as_ieee(v) for v in value)
    if isinstance(value, list):
        return [as_ieee(v) for v in value]
    return value


def to_scalar(text):
    """fuzzylite's Op::toScalar: a C number, nan, inf or -inf; ValueError otherwise."""
    text = text.strip()
    if _C_NUMBER.match(text):
        return float(text)
    if text in ('nan', 'inf', '-inf'):
        return float(text)
    raise ValueError('expected a number, got %r' % text)


def is_numeric(text):
    try:
        to_scalar(text)
        return True
    except ValueError:
        return False
