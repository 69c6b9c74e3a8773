"""fuzzylite 6.0's arithmetic, reimplemented: its tolerant comparisons, norms and hedges (pure, no rospy).

fuzzylite compares with an absolute tolerance ``MACHEPS`` = 1e-6 (``fl::fuzzylite::macheps``): two values
within it are equal, and "less than" means "less and not equal". Every term, hedge and defuzzifier of
``fl_terms`` and ``engine`` uses these helpers so the boundaries fall where fuzzylite's do.

Norms come twice: ``TNORMS``/``SNORMS`` map the FLL name to a scalar function (rule antecedents, the
activation of a term) and ``ARRAY_NORMS`` to the same formula over numpy arrays (the sampled output of a
Mamdani variable: implication and aggregation at every sample at once).
"""
import math

import numpy as np

MACHEPS = 1e-6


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


def scale(x, from_min, from_max, to_min, to_max):
    """fuzzylite's Op::scale: x mapped linearly from [from_min, from_max] to [to_min, to_max]."""
    return (to_max - to_min) / (from_max - from_min) * (x - from_min) + to_min


def _fmin(a, b):
    return a if a < b else b


def _fmax(a, b):
    return a if a > b else b


TNORMS = {
    'Minimum': _fmin,
    'AlgebraicProduct': lambda a, b: a * b,
    'BoundedDifference': lambda a, b: _fmax(0.0, a + b - 1.0),
    'DrasticProduct': lambda a, b: _fmin(a, b) if is_eq(_fmax(a, b), 1.0) else 0.0,
    'EinsteinProduct': lambda a, b: (a * b) / (2.0 - (a + b - a * b)),
    'HamacherProduct': lambda a, b: 0.0 if a + b == 0.0 else (a * b) / (a + b - a * b),
    'NilpotentMinimum': lambda a, b: _fmin(a, b) if is_gt(a + b, 1.0) else 0.0,
}

SNORMS = {
    'Maximum': _fmax,
    'AlgebraicSum': lambda a, b: a + b - a * b,
    'BoundedSum': lambda a, b: _fmin(1.0, a + b),
    'DrasticSum': lambda a, b: _fmax(a, b) if is_eq(_fmin(a, b), 0.0) else 1.0,
    'EinsteinSum': lambda a, b: (a + b) / (1.0 + a * b),
    'HamacherSum': lambda a, b: 1.0 if a * b == 1.0 else (a + b - 2.0 * a * b) / (1.0 - a * b),
    'NilpotentMaximum': lambda a, b: _fmax(a, b) if is_lt(a + b, 1.0) else 1.0,
    'NormalizedSum': lambda a, b: (a + b) / _fmax(1.0, a + b),
    'UnboundedSum': lambda a, b: a + b,
}


def _array_eq(a, b):
    return (a == b) | (np.abs(a - b) < MACHEPS)


def _safe_divide(numerator, denominator):
    with np.errstate(divide='ignore', invalid='ignore'):
        return numerator / denominator


ARRAY_NORMS = {
    'Minimum': np.minimum,
    'Maximum': np.maximum,
    'AlgebraicProduct': lambda a, b: a * b,
    'AlgebraicSum': lambda a, b: a + b - a * b,
    'BoundedDifference': lambda a, b: np.maximum(0.0, a + b - 1.0),
    'BoundedSum': lambda a, b: np.minimum(1.0, a + b),
    'DrasticProduct': lambda a, b: np.where(_array_eq(np.maximum(a, b), 1.0), np.minimum(a, b), 0.0),
    'DrasticSum': lambda a, b: np.where(_array_eq(np.minimum(a, b), 0.0), np.maximum(a, b), 1.0),
    'EinsteinProduct': lambda a, b: (a * b) / (2.0 - (a + b - a * b)),
    'EinsteinSum': lambda a, b: (a + b) / (1.0 + a * b),
    'HamacherProduct': lambda a, b: np.where(a + b == 0.0, 0.0, _safe_divide(a * b, a + b - a * b)),
    'HamacherSum': lambda a, b: np.where(a * b == 1.0, 1.0, _safe_divide(a + b - 2.0 * a * b, 1.0 - a * b)),
    'NilpotentMinimum': lambda a, b: np.where((a + b > 1.0) & ~_array_eq(a + b, 1.0), np.minimum(a, b), 0.0),
    'NilpotentMaximum': lambda a, b: np.where((a + b < 1.0) & ~_array_eq(a + b, 1.0), np.maximum(a, b), 1.0),
    'NormalizedSum': lambda a, b: (a + b) / np.maximum(1.0, a + b),
    'UnboundedSum': lambda a, b: a + b,
}
assert set(ARRAY_NORMS) == set(TNORMS) | set(SNORMS)


def _seldom(x):
    return math.sqrt(0.5 * x) if is_le(x, 0.5) else 1.0 - math.sqrt(0.5 * (1.0 - x))


def _extremely(x):
    return 2.0 * x * x if is_le(x, 0.5) else 1.0 - 2.0 * (1.0 - x) * (1.0 - x)


# 'any' is special (a proposition "is any" is 1 whatever the value): engine.Proposition handles it.
HEDGES = {
    'not': lambda x: 1.0 - x,
    'very': lambda x: x * x,
    'somewhat': math.sqrt,
    'seldom': _seldom,
    'extremely': _extremely,
    'any': lambda x: 1.0,
}
