"""Membership-function shapes: one scalar formula shared by every evaluator of a definition.

Every shape is reduced to a trapezoid (a, b, c, d) with a <= b <= c <= d (a triangle is b == c), the
piecewise-linear family fuzzylite and QtFuzzyLite design with. The boundary conventions are fuzzylite's:
membership is 0 outside [a, d], 1 on [b, c] (so a shoulder a == b is 1 at x == a), linear in between, and
0 at x == d unless c == d.
"""
import math

SHAPES = {'triangle': 3, 'trapezoid': 4}  # shape name -> number of vertices in the YAML list


class Shape(object):
    """A named term: its shape name, its YAML vertices and the equivalent trapezoid."""

    __slots__ = ('name', 'kind', 'vertices', 'trapezoid')

    def __init__(self, name, kind, vertices):
        self.name, self.kind, self.vertices = name, kind, tuple(float(v) for v in vertices)
        if kind == 'triangle':
            a, b, c = self.vertices
            self.trapezoid = (a, b, b, c)
        else:
            self.trapezoid = self.vertices

    def membership(self, x):
        return trapezoid(x, *self.trapezoid)


def parse_shape(name, spec, where):
    """``spec`` is the YAML list [shape, vertex, ...]; returns a Shape or raises ValueError with ``where``."""
    if not isinstance(spec, (list, tuple)) or not spec or spec[0] not in SHAPES:
        raise ValueError('%s term %r: expected [%s, vertices...], got %r'
                         % (where, name, '|'.join(sorted(SHAPES)), spec))
    kind, vertices = spec[0], list(spec[1:])
    if len(vertices) != SHAPES[kind]:
        raise ValueError('%s term %r: a %s takes %d vertices, got %d'
                         % (where, name, kind, SHAPES[kind], len(vertices)))
    try:
        vertices = [float(v) for v in vertices]
    except (TypeError, ValueError):
        raise ValueError('%s term %r: vertices must be numbers, got %r' % (where, name, spec[1:]))
    if not all(math.isfinite(v) for v in vertices):
        raise ValueError('%s term %r: vertices must be finite, got %r' % (where, name, spec[1:]))
    if any(later < earlier for earlier, later in zip(vertices, vertices[1:])):
        raise ValueError('%s term %r: vertices must be non-decreasing, got %r' % (where, name, spec[1:]))
    if vertices[0] == vertices[-1]:
        raise ValueError('%s term %r: zero-width support %r' % (where, name, spec[1:]))
    return Shape(name, kind, vertices)


def trapezoid(x, a, b, c, d):
    """Membership of ``x`` in the trapezoid (a, b, c, d), with fuzzylite's boundary conventions."""
    if x < a or x > d:
        return 0.0
    if x < b:
        return (x - a) / (b - a)
    if x <= c:
        return 1.0
    if x < d:
        return (d - x) / (d - c)
    return 0.0
