"""A wall-clock throttle for warnings in a racing simulation loop (no rospy, no rclpy): ROS throttles count
ROS time, which a simulator at 10x real time races through."""
import math
import time


class WallThrottle(object):
    """At most one call per ``period`` wall seconds: ``throttle()`` is True when one may go out now."""

    def __init__(self, period):
        self.period, self._last = period, -math.inf

    def __call__(self):
        now = time.monotonic()
        if now - self._last >= self.period:
            self._last = now
            return True
        return False
