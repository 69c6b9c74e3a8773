"""fuzzylite 6.0's defuzzifiers over the engine model (pure, no rospy).

* ``ClipCentroid``: the Centroid of a Maximum-aggregated, Minimum-implied output whose terms are
  Triangles and Trapezoids of height 1, computed without sampling at run time (below); what the general
  engine and the compiled fast path both use for such outputs, so they agree to the bit.
* ``integral(kind, low, high, xs, ys)``: Centroid, Bisector, MeanOfMaximum, SmallestOfMaximum and
  LargestOfMaximum over the aggregated output sampled at the cell midpoints, scanned as fuzzylite scans;
  ``SampledOutput``: an output's samples and its static terms' curves there, aggregated and integrated;
* ``weighted(...)``: WeightedAverage and WeightedSum. fuzzylite 6.0 infers the type of ``Automatic`` from
  the activated term (not the term it wraps), so Automatic always behaves as Tsukamoto here too.

fuzzylite's sampled centroid is sum(x_i * y_i) / sum(y_i) at x_i = low + (i + 0.5) * dx, with
y_i = max_t min(mu_t(x_i), w_t). ``ClipCentroid`` computes both sums exactly from prefix sums:
max over terms = inclusion-exclusion over the sets S of terms whose curves overlap,
max_t a_t = sum_S (-1)^(|S|+1) min_{t in S} a_t, and sum_i min(f_i, w) (f sorted) is read with one bisect.
"""
import bisect
import math

import numpy as np

from tutorial_controller.fuzzy.norms import ARRAY_NORMS
from tutorial_controller.fuzzy.numeric import ARITHMETIC_ERRORS, IEEE, MACHEPS, NAN, c_div, is_le

INTEGRAL_DEFUZZIFIERS = ('Centroid', 'Bisector', 'MeanOfMaximum', 'SmallestOfMaximum', 'LargestOfMaximum')
WEIGHTED_DEFUZZIFIERS = ('WeightedAverage', 'WeightedSum')
MAX_CLIP_SETS = 4096   # overlapping-term sets; a sane partition has about twice the number of terms


def midpoints(low, high, resolution):
    """The sample points of fuzzylite's integral defuzzifiers, computed as fuzzylite computes them."""
    dx = (high - low) / resolution
    return [low + (i + 0.5) * dx for i in range(resolution)]


class ClipCentroid(object):
    """``defuzzify(levels)``: the centroid for the activation level of each term (0 for none)."""

    @staticmethod
    def fits(output):
        """Whether ClipCentroid computes this output (the implications are checked by the caller)."""
        return (output.defuzzifier[0] == 'Centroid' and output.aggregation == 'Maximum'
                and math.isfinite(output.low + output.high) and bool(output.terms)
                and all(t.kind in ('Triangle', 'Trapezoid') and t.height == 1.0 for t in output.terms.values()))

    def __init__(self, output):
        xs = midpoints(output.low, output.high, output.defuzzifier[1])
        curves = [[term.membership(x) for x in xs] for term in output.terms.values()]
        sets = []
        frontier = [((t,), curve) for t, curve in enumerate(curves) if any(v > 0.0 for v in curve)]
        while frontier:
            grown = []
            for members, curve in frontier:
                sets.append(_clip_set(members, curve, xs))
                if len(sets) > MAX_CLIP_SETS:
                    raise ValueError('output terms overlap too much (> %d overlapping sets)' % MAX_CLIP_SETS)
                for t in range(members[-1] + 1, len(curves)):
                    overlap = [a if a < b else b for a, b in zip(curve, curves[t])]
                    if any(v > 0.0 for v in overlap):
                        grown.append((members + (t,), overlap))
            frontier = grown
        self.single = tuple(s for s in sets if not isinstance(s[0], tuple))   # (term, sign, values, ...)
        self.multi = tuple(s for s in sets if isinstance(s[0], tuple))         # (members, sign, values, ...)

    def defuzzify(self, levels):
        area = moment = 0.0
        bisect_left = bisect.bisect_left
        for term, sign, values, count, prefix_f, prefix_xf, suffix_x in self.single:
            level = levels[term]
            if level > 0.0:
                k = bisect_left(values, level)
                area += prefix_f[k]
                moment += prefix_xf[k]
                if k < count:
                    area += level * (count - k)
                    moment += level * suffix_x[k]
        for members, sign, values, count, prefix_f, prefix_xf, suffix_x in self.multi:
            level = min([levels[t] for t in members])
            if level > 0.0:
                k = bisect_left(values, level)
                part_area, part_moment = prefix_f[k], prefix_xf[k]
                if k < count:
                    part_area += level * (count - k)
                    part_moment += level * suffix_x[k]
                area += sign * part_area
                moment += sign * part_moment
        return c_div(moment, area)


def _clip_set(members, curve, xs):
    """(members, sign, sorted positive samples of the curve, their count, prefix sums of f and x*f,
    suffix sums of x): sum_i min(f_i, w) = prefix_f[k] + w * (count - k) with k = bisect(values, w)."""
    pairs = sorted((f, x) for f, x in zip(curve, xs) if f > 0.0)
    values = [f for f, _ in pairs]
    prefix_f, prefix_xf = [0.0], [0.0]
    for f, x in pairs:
        prefix_f.append(prefix_f[-1] + f)
        prefix_xf.append(prefix_xf[-1] + x * f)
    suffix_x = [0.0] * (len(pairs) + 1)
    for j in range(len(pairs) - 1, -1, -1):
        suffix_x[j] = suffix_x[j + 1] + pairs[j][1]
    head = members if len(members) > 1 else members[0]
    return (head, 1.0 if len(members) % 2 else -1.0, values, len(pairs), prefix_f, prefix_xf, suffix_x)


def _safe_membership(term, x):
    try:
        return float(term.membership(x))
    except ARITHMETIC_ERRORS:
        with IEEE():
            return float(term.ieee().membership(np.float64(x)))


def _safe_value(term, x, state):
    try:
        return float(term.value(x, state))
    except ARITHMETIC_ERRORS:
        with IEEE():
            return float(term.ieee().value(np.float64(x), state))


class SampledOutput(object):
    """An integral output's sample points and its static terms' curves there (for one flavour's terms);
    ``defuzzify(fired, state)`` over the activated terms [(term, degree, implication)] in firing order."""

    def __init__(self, output, terms):
        low, high, resolution = output.low, output.high, output.defuzzifier[1]
        self.grids = [np.array(midpoints(low, high, resolution))]
        if output.defuzzifier[0] == 'Bisector':
            dx = (high - low) / resolution
            self.grids.append(np.array([high - (i + 0.5) * dx for i in range(resolution)]))
        self.curves = {id(t): [np.array([_safe_membership(t, x) for x in g.tolist()]) for g in self.grids]
                       for t in terms if t.static}
        self.output = output

    def defuzzify(self, fired, state):
        output = self.output
        aggregation = ARRAY_NORMS[output.aggregation]
        aggregated = []
        with IEEE():
            for grid_index, grid in enumerate(self.grids):
                mu = np.zeros(len(grid))
                for term, degree, implication in fired:
                    curve = self.curves.get(id(term))
                    values = curve[grid_index] if curve is not None else \
                        np.array([_safe_value(term, x, state) for x in grid.tolist()])
                    mu = aggregation(mu, ARRAY_NORMS[implication](values, np.float64(degree)))
                aggregated.append(mu)
        right = (self.grids[1], aggregated[1]) if len(self.grids) > 1 else (None, None)
        return integral(output.defuzzifier[0], output.low, output.high, self.grids[0], aggregated[0], *right)


def activation_degree(fired, term, aggregation):
    """An output's activation of ``term`` so far (fuzzylite's Aggregated::activationDegree): the
    aggregation of its degrees in ``fired``, their sum without an aggregation."""
    result = 0.0
    for activated, degree, _ in fired:
        if activated is term:
            result = aggregation(result, degree) if aggregation else result + degree
    return result


def integral(kind, low, high, xs, ys, right_xs=None, right_ys=None):
    """fuzzylite's integral defuzzifiers over the samples ``ys`` at ``xs`` (numpy arrays); the Bisector
    also takes the samples from the right end, ``right_xs``/``right_ys``."""
    if not math.isfinite(low + high):
        return NAN
    if kind == 'Centroid':
        with np.errstate(all='ignore'):
            return float(np.float64((xs * ys).sum()) / np.float64(ys.sum()))
    if kind == 'Bisector':
        left_ys, right_ys, left_xs, right_xs = ys.tolist(), right_ys.tolist(), xs.tolist(), right_xs.tolist()
        left = right = 0
        left_area = right_area = 0.0
        x_left, x_right = low, high
        for _ in range(len(left_xs)):
            if is_le(left_area, right_area):
                x_left = left_xs[left]
                left_area += left_ys[left]
                left += 1
            else:
                x_right = right_xs[right]
                right_area += right_ys[right]
                right += 1
        return c_div(left_area * x_right + right_area * x_left, left_area + right_area)
    return _maximum(kind, low, high, xs.tolist(), ys.tolist())


def _maximum(kind, low, high, xs, ys):
    """Smallest, largest or mean of maximum as fuzzylite scans: from the range ends, y_max = -1, with its
    tolerant comparisons inlined (y > m: not within MACHEPS and greater; NaN samples never compare)."""
    eps = MACHEPS
    y_max = -1.0
    if kind == 'SmallestOfMaximum':
        smallest = low
        for x, y in zip(xs, ys):
            if y != y_max and abs(y - y_max) >= eps and y > y_max:
                y_max, smallest = y, x
        return smallest
    if kind == 'LargestOfMaximum':
        largest = high
        for x, y in zip(xs, ys):
            if y == y_max or abs(y - y_max) < eps or y > y_max:
                y_max, largest = y, x
        return largest
    smallest, largest, same_plateau = low, high, False
    for x, y in zip(xs, ys):
        equal = y == y_max or abs(y - y_max) < eps
        if not equal and y > y_max:
            y_max, smallest, largest, same_plateau = y, x, x, True
        elif same_plateau and equal:
            largest = x
        elif not equal and y < y_max:
            same_plateau = False
    return 0.5 * (largest + smallest)


def weighted(kind, kind_type, output, fired, state):
    """WeightedAverage / WeightedSum over ``fired`` [(term, degree, implication)]."""
    tsukamoto = kind_type != 'TakagiSugeno'   # Automatic: Tsukamoto, as fuzzylite 6.0 infers it
    total = weights = 0.0
    low, high = output.low, output.high
    for term, w, _ in fired:
        z = term.tsukamoto(w, low, high, state) if tsukamoto else term.value(w, state)
        total += w * z
        weights += w
    if kind == 'WeightedSum':
        return total
    return c_div(total, weights)
