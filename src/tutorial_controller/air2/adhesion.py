"""Magnetic adhesion of AIR-2's wheels (pure; no rospy).

Each wheel is pulled toward the tank along the local surface normal with

    F(gap) = F0 / (1 + (gap / g0)^3)   for gap <= max_gap,   0 beyond,

where ``gap`` is the air gap between the wheel's rim and the steel (a penetrating contact counts as 0).
The sizing rule: on a vertical wall the wheels' normal forces sum to the magnetic pull, and
friction must hold twice the weight, mu * 4 * F0 >= 2 * m * g.
"""


class MagneticAdhesion(object):
    """The attraction law of one wheel."""

    def __init__(self, peak_force, characteristic_gap, max_gap):
        if not (peak_force >= 0 and characteristic_gap > 0 and max_gap > 0):
            raise ValueError('need peak_force >= 0, characteristic_gap > 0, max_gap > 0; got %r, %r, %r'
                             % (peak_force, characteristic_gap, max_gap))
        self.peak_force = float(peak_force)
        self.characteristic_gap = float(characteristic_gap)
        self.max_gap = float(max_gap)

    def force(self, gap):
        """Magnitude (N) of the pull toward the surface at this air gap (m)."""
        if gap > self.max_gap:
            return 0.0
        gap = max(gap, 0.0)
        return self.peak_force / (1.0 + (gap / self.characteristic_gap) ** 3)


def minimum_peak_force(mass, gravity, friction, wheels=4, safety=2.0):
    """The smallest F0 (N per wheel) that satisfies mu * wheels * F0 >= safety * m * g on a vertical wall."""
    return safety * mass * gravity / (friction * wheels)


def holding_margin(peak_force, mass, gravity, friction, wheels=4):
    """mu * sum(N) / (m * g) on a vertical wall with every wheel in contact: how many weights friction holds."""
    return friction * wheels * peak_force / (mass * gravity)
