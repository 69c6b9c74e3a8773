"""fuzzylite 6.0's T-norms and S-norms, by their FLL names (pure, no rospy).

``TNORMS``/``SNORMS`` map the name to the scalar formula (rule antecedents, implication and aggregation of
one value); ``ARRAY_NORMS`` to the same formula over numpy arrays (a Mamdani output's samples at once),
with fuzzylite's NaN-skipping min/max (``np.fmin``/``np.fmax``) and tolerant comparisons.
"""
import numpy as np

from tutorial_controller.fuzzy.numeric import MACHEPS, fl_max, fl_min, is_eq, is_gt, is_lt


def _hamacher_product(a, b):
    return 0.0 if is_eq(a + b, 0.0) else (a * b) / (a + b - a * b)


def _hamacher_sum(a, b):
    return 1.0 if is_eq(a * b, 1.0) else (a + b - 2.0 * a * b) / (1.0 - a * b)


TNORMS = {
    'Minimum': fl_min,
    'AlgebraicProduct': lambda a, b: a * b,
    'BoundedDifference': lambda a, b: fl_max(0.0, a + b - 1.0),
    'DrasticProduct': lambda a, b: fl_min(a, b) if is_eq(fl_max(a, b), 1.0) else 0.0,
    'EinsteinProduct': lambda a, b: (a * b) / (2.0 - (a + b - a * b)),
    'HamacherProduct': _hamacher_product,
    'NilpotentMinimum': lambda a, b: fl_min(a, b) if is_gt(a + b, 1.0) else 0.0,
}

SNORMS = {
    'Maximum': fl_max,
    'AlgebraicSum': lambda a, b: a + b - (a * b),
    'BoundedSum': lambda a, b: fl_min(1.0, a + b),
    'DrasticSum': lambda a, b: fl_max(a, b) if is_eq(fl_min(a, b), 0.0) else 1.0,
    'EinsteinSum': lambda a, b: (a + b) / (1.0 + a * b),
    'HamacherSum': _hamacher_sum,
    'NilpotentMaximum': lambda a, b: fl_max(a, b) if is_lt(a + b, 1.0) else 1.0,
    'NormalizedSum': lambda a, b: (a + b) / fl_max(1.0, a + b),
    'UnboundedSum': lambda a, b: a + b,
}


def _eq(a, b):
    return (a == b) | (np.abs(a - b) < MACHEPS) | (np.isnan(a) & np.isnan(b))


def _divide(numerator, denominator):
    with np.errstate(all='ignore'):
        return numerator / denominator


ARRAY_NORMS = {
    'Minimum': np.fmin,
    'Maximum': np.fmax,
    'AlgebraicProduct': lambda a, b: a * b,
    'AlgebraicSum': lambda a, b: a + b - (a * b),
    'BoundedDifference': lambda a, b: np.fmax(0.0, a + b - 1.0),
    'BoundedSum': lambda a, b: np.fmin(1.0, a + b),
    'DrasticProduct': lambda a, b: np.where(_eq(np.fmax(a, b), 1.0), np.fmin(a, b), 0.0),
    'DrasticSum': lambda a, b: np.where(_eq(np.fmin(a, b), 0.0), np.fmax(a, b), 1.0),
    'EinsteinProduct': lambda a, b: _divide(a * b, 2.0 - (a + b - a * b)),
    'EinsteinSum': lambda a, b: _divide(a + b, 1.0 + a * b),
    'HamacherProduct': lambda a, b: np.where(_eq(a + b, 0.0), 0.0, _divide(a * b, a + b - a * b)),
    'HamacherSum': lambda a, b: np.where(_eq(a * b, 1.0), 1.0, _divide(a + b - 2.0 * a * b, 1.0 - a * b)),
    'NilpotentMinimum': lambda a, b: np.where((a + b > 1.0) & ~_eq(a + b, 1.0), np.fmin(a, b), 0.0),
    'NilpotentMaximum': lambda a, b: np.where((a + b < 1.0) & ~_eq(a + b, 1.0), np.fmax(a, b), 1.0),
    'NormalizedSum': lambda a, b: _divide(a + b, np.fmax(1.0, a + b)),
    'UnboundedSum': lambda a, b: a + b,
}
assert set(ARRAY_NORMS) == set(TNORMS) | set(SNORMS)
