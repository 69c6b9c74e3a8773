"""Wall-clock liveness of a running goal, pure (times: float wall seconds, integer ROS nanoseconds).

``Liveness(timeout_s)``: ROS time must move, and every sensor must deliver, at least once every ``timeout_s``
wall seconds; else ``problem`` names what stood still. A killed simulator stops /clock, so no ROS-time
timeout could ever fire: the wall clock is the only witness.
"""
import math


class Liveness(object):
    """See the module docstring. ``observe(wall, ros_ns)`` at every look at the clock; ``problem(wall,
    arrivals)`` with ``arrivals`` a list of (sensor name, wall time of its last message or None)."""

    def __init__(self, timeout_s):
        if not (timeout_s > 0 and math.isfinite(timeout_s)):
            raise ValueError('liveness timeout must be finite and > 0, got %r' % (timeout_s,))
        self.timeout_s = float(timeout_s)
        self._ros_ns = None
        self._moved_wall = None

    def observe(self, wall, ros_ns):
        if self._ros_ns is None or ros_ns != self._ros_ns:
            self._ros_ns, self._moved_wall = ros_ns, wall

    def problem(self, wall, arrivals):
        if self._moved_wall is not None and wall - self._moved_wall > self.timeout_s:
            return 'ROS time stood still at %.3f s for %.2f wall s (~liveness_timeout %g s)' % (
                self._ros_ns / 1e9, wall - self._moved_wall, self.timeout_s)
        for name, arrived in arrivals:
            if arrived is not None and wall - arrived > self.timeout_s:
                return '%s silent for %.2f wall s (~liveness_timeout %g s)' % (name, wall - arrived, self.timeout_s)
        return None
