"""The tank unrolled (pure): R * longitude along the equator, R * latitude up; scalars and arrays alike."""
import math

import numpy as np

from tutorial_controller.air2.unrolled import unroll


def test_unroll_points_and_arrays():
    along, up = unroll(7.5, 0.0, 0.0, 7.5)
    assert along == 0.0 and up == 0.0
    along, up = unroll(0.0, 2.0, 0.0, 7.5)
    assert abs(along - 7.5 * math.pi / 2) < 1e-12 and up == 0.0
    r = 7.55   # the wheel contact is off the surface: latitude from the direction, not the radius
    along, up = unroll(r * math.cos(0.1), 0.0, r * math.sin(0.1), 7.5)
    assert abs(up - 0.75) < 1e-12
    xs = np.array([1.0, 0.0, -1.0])
    along, up = unroll(xs, np.array([0.0, 1.0, 0.0]), np.zeros(3), 2.0)
    assert np.allclose(along, [0.0, math.pi, 2.0 * math.pi]) and np.allclose(up, 0.0)
