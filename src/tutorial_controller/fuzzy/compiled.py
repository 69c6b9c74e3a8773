"""Fast exact evaluation of a fuzzy definition: Mamdani min/max with fuzzylite's sampled centroid.

fuzzylite's centroid samples the aggregated output at the midpoints x_i = low + (i + 0.5) * dx of
``resolution`` equal cells and returns sum(x_i * y_i) / sum(y_i), where y_i = max_t min(mu_t(x_i), w_t) and
w_t is the firing strength of output term t. This module computes those two sums exactly without touching
the samples at run time:

* max over terms = inclusion-exclusion over the sets S of terms whose supports overlap:
  max_t a_t = sum_S (-1)^(|S|+1) min_{t in S} a_t, and min_{t in S} min(mu_t, w_t) = min(f_S, w_S) with
  f_S = min_{t in S} mu_t (a fixed sampled curve) and w_S = min_{t in S} w_t. Terms that never overlap
  contribute nothing, so a usual partition needs only the terms and their neighbour pairs.
* sum_i min(f_i, w) and sum_i x_i min(f_i, w) are piecewise linear in w: with f sorted and prefix sums,
  one bisect gives both.

The result equals the direct sampled evaluation (``evaluate_reference``) to rounding (about 1e-15), so it
matches fuzzylite up to fuzzylite's own 1e-6 comparison tolerance at breakpoints. A call costs a few
microseconds of plain Python (no numpy). Compiled tables are immutable and cached by the definition's
digest; ``evaluate`` keeps no state, so one compiled controller is safe to share between threads.
"""
import bisect
import itertools
import threading

from tutorial_controller.fuzzy.membership import trapezoid

_CACHE = {}
_CACHE_LOCK = threading.Lock()
MAX_CLIP_SETS = 4096   # overlapping-term sets; a sane partition has about twice the number of terms


def compile_definition(definition):
    """The CompiledController for ``definition``, built once per distinct definition (digest).

    A general definition (FLL beyond the YAML format) gets a new ``engine.GeneralController`` each call:
    the general path is slower and keeps state (lock-previous), so it is never shared.
    """
    if definition.is_general:
        from tutorial_controller.fuzzy.engine import GeneralController
        return GeneralController(definition)
    with _CACHE_LOCK:
        compiled = _CACHE.get(definition.digest)
        if compiled is None:
            compiled = _CACHE[definition.digest] = CompiledController(definition)
        return compiled


def output_samples(definition):
    """The centroid's sample points, computed as fuzzylite computes them."""
    low, high, n = definition.output.low, definition.output.high, definition.resolution
    dx = (high - low) / n
    return [low + (i + 0.5) * dx for i in range(n)]


class _ClipSet(object):
    """Sorted samples of f_S = min over a set of output terms, with the prefix sums of the clip integrals."""

    __slots__ = ('members', 'sign', 'values', 'count', 'prefix_f', 'prefix_xf', 'suffix_x')

    def __init__(self, members, curve, xs):
        self.members = members
        self.sign = 1.0 if len(members) % 2 else -1.0
        pairs = sorted((f, x) for f, x in zip(curve, xs) if f > 0.0)
        self.values = [f for f, _ in pairs]
        self.count = len(pairs)
        self.prefix_f, self.prefix_xf = [0.0], [0.0]
        for f, x in pairs:
            self.prefix_f.append(self.prefix_f[-1] + f)
            self.prefix_xf.append(self.prefix_xf[-1] + x * f)
        self.suffix_x = [0.0] * (self.count + 1)
        for j in range(self.count - 1, -1, -1):
            self.suffix_x[j] = self.suffix_x[j + 1] + pairs[j][1]


class CompiledController(object):
    """``evaluate(*inputs) -> output`` for one definition; immutable after construction."""

    def __init__(self, definition):
        self.definition = definition
        self.input_count = len(definition.inputs)
        self._inputs = [(v.low, v.high, [s.trapezoid for s in v.terms.values()]) for v in definition.inputs]
        self._clamp = definition.out_of_range == 'clamp'
        self._default = definition.default
        self._product = definition.and_operator == 'product'
        self._rule_table = {}
        for antecedent, consequent in definition.rules:
            self._rule_table[antecedent] = consequent
        self._output_terms = len(definition.output.terms)
        xs = output_samples(definition)
        curves = [[trapezoid(x, *shape.trapezoid) for x in xs] for shape in definition.output.terms.values()]
        self.clip_sets = _clip_sets(curves, xs)
        # Flat tuples for the hot loop: singletons (no min over members) apart from the overlap sets.
        self._single = tuple((c.members[0], c.values, c.count, c.prefix_f, c.prefix_xf, c.suffix_x)
                             for c in self.clip_sets if len(c.members) == 1)
        self._multi = tuple((c.members, c.sign, c.values, c.count, c.prefix_f, c.prefix_xf, c.suffix_x)
                            for c in self.clip_sets if len(c.members) > 1)
        if self.input_count == 2 and not self._product:
            self.evaluate = self._evaluate_two_min

    def memberships(self, index, value):
        """Memberships of input ``index`` at ``value`` (after the out-of-range mode), one per term."""
        low, high, shapes = self._inputs[index]
        if not low <= value <= high:
            if value != value:
                raise ValueError('%s = NaN' % self.definition.inputs[index].name)
            if not self._clamp:
                return [0.0] * len(shapes)
            value = low if value < low else high
        return [trapezoid(value, a, b, c, d) for a, b, c, d in shapes]

    def firing_strengths(self, *inputs):
        """Strength of each output term: max over its rules of the antecedents' AND."""
        if len(inputs) != self.input_count:
            raise TypeError('%s takes %d inputs, got %d' % (self.definition.name, self.input_count, len(inputs)))
        fired = []
        for index, value in enumerate(inputs):
            fired.append([(term, mu) for term, mu in enumerate(self.memberships(index, value)) if mu > 0.0])
        strengths = [0.0] * self._output_terms
        table = self._rule_table
        for combination in itertools.product(*fired):
            consequent = table.get(tuple(term for term, _ in combination))
            if consequent is None:
                continue
            if self._product:
                degree = 1.0
                for _, mu in combination:
                    degree *= mu
            else:
                degree = min(mu for _, mu in combination)
            if degree > strengths[consequent]:
                strengths[consequent] = degree
        return strengths

    def defuzzify(self, strengths):
        """fuzzylite's sampled centroid of the min-clipped, max-aggregated output; default if nothing fired."""
        area = moment = 0.0
        bisect_left = bisect.bisect_left
        for term, values, count, prefix_f, prefix_xf, suffix_x in self._single:
            level = strengths[term]
            if level > 0.0:
                k = bisect_left(values, level)
                area += prefix_f[k] + level * (count - k)
                moment += prefix_xf[k] + level * suffix_x[k]
        if area <= 0.0:
            return self._default
        for members, sign, values, count, prefix_f, prefix_xf, suffix_x in self._multi:
            level = min([strengths[t] for t in members])
            if level > 0.0:
                k = bisect_left(values, level)
                area += sign * (prefix_f[k] + level * (count - k))
                moment += sign * (prefix_xf[k] + level * suffix_x[k])
        return moment / area

    def _evaluate_two_min(self, first, second):
        """evaluate() for the common two-input, min-AND controller, without the generic loops."""
        fired_first = [(t, mu) for t, mu in enumerate(self.memberships(0, first)) if mu > 0.0]
        fired_second = [(t, mu) for t, mu in enumerate(self.memberships(1, second)) if mu > 0.0]
        strengths = [0.0] * self._output_terms
        table = self._rule_table
        for i, mu_i in fired_first:
            for j, mu_j in fired_second:
                consequent = table.get((i, j))
                if consequent is not None:
                    degree = mu_i if mu_i < mu_j else mu_j
                    if degree > strengths[consequent]:
                        strengths[consequent] = degree
        return self.defuzzify(strengths)

    def evaluate(self, *inputs):
        """The crisp output for one value per input (replaced by a specialised path for two min-AND inputs)."""
        return self.defuzzify(self.firing_strengths(*inputs))


def _clip_sets(curves, xs):
    """Every set of output terms whose sampled curves overlap somewhere, as _ClipSets (singletons first)."""
    sets = []
    frontier = [((t,), curve) for t, curve in enumerate(curves) if any(v > 0.0 for v in curve)]
    while frontier:
        grown = []
        for members, curve in frontier:
            sets.append(_ClipSet(members, curve, xs))
            if len(sets) > MAX_CLIP_SETS:
                raise ValueError('output terms overlap too much (> %d overlapping sets)' % MAX_CLIP_SETS)
            for t in range(members[-1] + 1, len(curves)):
                overlap = [min(a, b) for a, b in zip(curve, curves[t])]
                if any(v > 0.0 for v in overlap):
                    grown.append((members + (t,), overlap))
        frontier = grown
    return sets


def evaluate_reference(definition, inputs, resolution=None):
    """Direct numpy defuzzification over the samples (the textbook path): a check of the compiled one.

    ``resolution`` overrides the definition's, e.g. a fine one to approximate the continuous centroid.
    """
    import numpy as np
    strengths = compile_definition(definition).firing_strengths(*inputs)
    n = resolution or definition.resolution
    low, high = definition.output.low, definition.output.high
    xs = low + (np.arange(n) + 0.5) * ((high - low) / n)
    aggregated = np.zeros(n)
    for strength, shape in zip(strengths, definition.output.terms.values()):
        if strength > 0.0:
            mu = _trapezoid_array(xs, *shape.trapezoid)
            aggregated = np.maximum(aggregated, np.minimum(mu, strength))
    area = aggregated.sum()
    return float((xs * aggregated).sum() / area) if area > 0.0 else definition.default


def _trapezoid_array(xs, a, b, c, d):
    """membership.trapezoid over an array (same conventions), for the reference path."""
    import numpy as np
    with np.errstate(divide='ignore', invalid='ignore'):
        rising = np.where(xs < b, (xs - a) / (b - a), 1.0)
        falling = np.where(xs > c, (d - xs) / (d - c), 1.0)
    mu = np.minimum(rising, falling)
    return np.where((xs < a) | (xs >= d) & (d > c) | (xs > d), 0.0, mu)
