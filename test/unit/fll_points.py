"""Points to compare an engine with the fuzzylite program: every breakpoint of every input term, points
1e-7 .. 1e-5 either side of each (where fuzzylite's 1e-6 tolerance decides), a grid over each range and
points outside it; and the comparison of two outputs (NaN equals NaN, inf equals inf, else within 1e-6)."""
import itertools
import math
import random

OFFSETS = (0.0, 1e-7, 5e-7, 9.9e-7, 1e-6, 1.01e-6, 2e-6, 1e-5)
TOLERANCE = 1e-6


def axis(variable, grid=9):
    low, high = variable.low, variable.high
    if not (math.isfinite(low) and math.isfinite(high)):
        low, high = -10.0, 10.0
    span = (high - low) or 1.0
    values = {low - 0.25 * span, high + 0.25 * span}
    values.update(low + span * i / (grid - 1) for i in range(grid))
    for term in variable.terms.values():
        for vertex in getattr(term, 'params', ()):
            if math.isfinite(vertex):
                for offset in OFFSETS:
                    values.update((vertex - offset, vertex + offset))
    return sorted(values)


def points(definition, count, seed=0):
    """``count`` points (or all of the product when smaller), drawn reproducibly from the axes."""
    axes = [axis(v) for v in definition.inputs]
    if not axes:
        return [()]
    total = 1
    for values in axes:
        total *= len(values)
    if total <= count:
        return [tuple(p) for p in itertools.product(*axes)]
    rng = random.Random(seed)
    return [tuple(rng.choice(values) for values in axes) for _ in range(count)]


def same(ours, theirs):
    if math.isnan(theirs) or math.isnan(ours):
        return math.isnan(theirs) and math.isnan(ours)
    if math.isinf(theirs) or math.isinf(ours):
        return ours == theirs or abs(ours - theirs) <= TOLERANCE * abs(theirs)
    return abs(ours - theirs) <= max(TOLERANCE, 1e-9 * abs(theirs))
