"""Planar dead reckoning of body velocities (pure; no rospy).

Integrates (x_dot, y_dot, theta_dot), given in the body frame, into a pose (x, y, yaw) in the plane the
robot started in. On the tank this is the tangent plane at the start: good for the short paths of the
odometry's users (velocity feedback needs only the twist), drifting from the sphere as the path grows.
"""
import math


class DeadReckoning(object):
    def __init__(self, x=0.0, y=0.0, yaw=0.0):
        self.x, self.y, self.yaw = float(x), float(y), float(yaw)

    def update(self, x_dot, y_dot, theta_dot, dt):
        """Advances by ``dt`` s at constant body velocity (midpoint heading); returns (x, y, yaw)."""
        heading = self.yaw + 0.5 * theta_dot * dt
        cos_h, sin_h = math.cos(heading), math.sin(heading)
        self.x += (x_dot * cos_h - y_dot * sin_h) * dt
        self.y += (x_dot * sin_h + y_dot * cos_h) * dt
        self.yaw = math.atan2(math.sin(self.yaw + theta_dot * dt), math.cos(self.yaw + theta_dot * dt))
        return self.x, self.y, self.yaw
