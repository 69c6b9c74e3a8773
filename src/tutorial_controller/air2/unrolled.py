"""The tank's surface unrolled flat (pure, no rospy): a point on the sphere as (along the equator,
up the tank) = (R * longitude, R * latitude), in metres, as the experiment's path plot and the dashboard
draw it. Works on scalars and on numpy arrays alike.
"""
import numpy as np


def unroll(x, y, z, tank_radius):
    """(R * longitude, R * latitude) of the point(s) (x, y, z) in the tank's frame (origin at its centre)."""
    x, y, z = np.asarray(x, dtype=float), np.asarray(y, dtype=float), np.asarray(z, dtype=float)
    longitude = np.arctan2(y, x)
    latitude = np.arcsin(np.clip(z / np.sqrt(x * x + y * y + z * z), -1.0, 1.0))
    return tank_radius * longitude, tank_radius * latitude
