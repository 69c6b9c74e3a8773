"""Kinematics of AIR-2's four steerable wheels in a cross (pure; no rospy).

Conventions (a contract shared by the simulator, the odometry and the controllers):

* Wheel order everywhere: ``WHEELS = ('front', 'rear', 'left', 'right')`` (as in MotionControl feedback).
  Joints ``<wheel>_steer_joint`` (servo, rad) and ``<wheel>_wheel_joint`` (motor, rad/s); joint_states
  lists them as ``JOINT_NAMES`` (the four steering joints, then the four wheel joints).
* Body frame: x forward (towards the front wheel), y left, z out of the tank surface. Body velocity
  ``xi = (x_dot, y_dot, theta_dot)``: m/s, m/s, rad/s (theta_dot counter-clockwise about z).
* Cross layout: the steering axes stand at front (+a, 0), rear (-a, 0), left (0, +a), right (0, -a);
  ``a`` is ``half_span``. Each steering axis passes through its wheel's contact point.
* Steering angle beta (rad) is the direction the wheel rolls in when its speed is positive, measured from
  body x about body z: 0 rolls forward, +pi/2 rolls to the left. Wheel speed omega (rad/s) is positive
  when the wheel rolls along beta; the contact point then moves at ``wheel_radius * omega``.
* The servos turn only within ``steer_limits`` (default [-pi/2, pi/2]); a direction outside them is
  reached by steering to the opposite direction and reversing the wheel. The range must span at least
  pi so that every direction has one reachable representation.

Rigid-body constraint (no slip): the contact point of wheel i at (px, py) moves at
``(x_dot - theta_dot * py, y_dot + theta_dot * px)``.

API::

    kin = CrossKinematics(half_span=0.18, wheel_radius=0.05)
    beta, omega = kin.inverse(x_dot, y_dot, theta_dot, current_steering=None)   # 4 + 4 floats
    x_dot, y_dot, theta_dot = kin.forward(beta, omega)                 # closed form (cross layout)
    x_dot, y_dot, theta_dot = kin.forward_least_squares(beta, omega)   # general least squares

``inverse`` returns numpy arrays in wheel order. For the pure rotation it gives the chapter's orientation
pose: front and rear at +-90 degrees, left and right at 0.
"""
import math

import numpy as np

from tutorial_controller import params as P

WHEELS = ('front', 'rear', 'left', 'right')
# Joint names of the URDF, and their order in joint_states: the four servos, then the four motors.
STEER_JOINTS = tuple('%s_steer_joint' % w for w in WHEELS)
WHEEL_JOINTS = tuple('%s_wheel_joint' % w for w in WHEELS)
JOINT_NAMES = STEER_JOINTS + WHEEL_JOINTS
# Command topics of each wheel module (relative: under the robot's namespace): speed (rad/s), angle (rad).
WHEEL_COMMAND = '%s_wheel/command'
STEER_COMMAND = '%s_steer/command'
# Unit positions of the steering axes in the cross, scaled by half_span; same order as WHEELS.
CROSS_LAYOUT = ((1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0))
# Below this contact speed (m/s) a wheel's direction is undefined: it keeps its current steering angle.
STILL_SPEED = 1e-9

# AIR-2's geometry as private params of every node that needs it (config/air2.yaml; the simulator checks
# them against the URDF).
GEOMETRY_PARAMS = [
    P.Param('wheel_radius', 0.05, float, P.positive, 'm; must match the URDF (the simulator checks)'),
    P.Param('half_span', 0.18, float, P.positive, 'distance of each steering axis from the centre, m; '
            'must match the URDF (the simulator checks)'),
]


def wrap_angle(angle):
    """The angle in [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


class CrossKinematics(object):
    """Inverse and forward kinematics of the cross of four steerable wheels."""

    def __init__(self, half_span, wheel_radius, steer_limits=(-math.pi / 2, math.pi / 2)):
        low, high = (float(v) for v in steer_limits)
        if not (half_span > 0 and wheel_radius > 0):
            raise ValueError('half_span and wheel_radius must be > 0, got %r, %r' % (half_span, wheel_radius))
        if not (math.isfinite(low) and math.isfinite(high)) or high - low < math.pi - 1e-12:
            raise ValueError('steer_limits must span at least pi so that every direction is reachable, '
                             'got [%r, %r]' % (low, high))
        self.half_span = float(half_span)
        self.wheel_radius = float(wheel_radius)
        self.steer_limits = (low, high)
        self.positions = np.array(CROSS_LAYOUT) * self.half_span   # (4, 2)
        # Rows map xi to the contact velocity: [vx_i; vy_i] = [[1, 0, -py], [0, 1, px]] xi.
        self._velocity_matrix = np.zeros((8, 3))
        for i, (px, py) in enumerate(self.positions):
            self._velocity_matrix[2 * i] = (1.0, 0.0, -py)
            self._velocity_matrix[2 * i + 1] = (0.0, 1.0, px)

    def contact_velocities(self, x_dot, y_dot, theta_dot):
        """(4, 2) array: each wheel's contact velocity in the body frame, m/s."""
        return (self._velocity_matrix @ np.array([x_dot, y_dot, theta_dot], dtype=float)).reshape(4, 2)

    def reachable_steering(self, direction, speed, current=None):
        """The steering angle within the limits and the signed contact speed that roll along ``direction``.

        ``direction`` (rad) and ``speed`` (m/s, >= 0) describe the wanted contact velocity. Of the two
        representations (direction, +speed) and (direction + pi, -speed) the one inside the servo range is
        chosen; when both are inside, the one nearer ``current`` (the present steering angle), else the
        unreversed one.
        """
        low, high = self.steer_limits
        candidates = []
        for angle, signed in ((direction, speed), (direction + math.pi, -speed)):
            # The representative of this direction nearest the middle of the range, then any 2*pi shift
            # that still fits.
            middle = 0.5 * (low + high)
            base = middle + wrap_angle(angle - middle)
            for shifted in (base, base - 2 * math.pi, base + 2 * math.pi):
                if low - 1e-12 <= shifted <= high + 1e-12:
                    candidates.append((min(max(shifted, low), high), signed))
        if not candidates:   # impossible with a range >= pi; kept as a clear failure, not a silent clip
            raise ValueError('direction %r not reachable within steer_limits %r' % (direction, self.steer_limits))
        if current is None:
            return candidates[0]
        return min(candidates, key=lambda c: abs(c[0] - current))

    def inverse(self, x_dot, y_dot, theta_dot, current_steering=None):
        """Body velocity -> (steering angles [rad], wheel speeds [rad/s]), numpy arrays in wheel order.

        A wheel whose contact point does not move keeps ``current_steering`` (0 when not given) with
        speed 0. ``current_steering`` also breaks ties when the servo range exceeds pi.
        """
        values = (x_dot, y_dot, theta_dot)
        if not all(math.isfinite(v) for v in values):
            raise ValueError('body velocity must be finite, got %r' % (values,))
        current = np.zeros(4) if current_steering is None else np.asarray(current_steering, dtype=float)
        steering, speeds = np.zeros(4), np.zeros(4)
        for i, (vx, vy) in enumerate(self.contact_velocities(*values)):
            speed = math.hypot(vx, vy)
            if speed < STILL_SPEED:
                low, high = self.steer_limits
                steering[i] = min(max(current[i], low), high)
                continue
            steering[i], signed = self.reachable_steering(
                math.atan2(vy, vx), speed, None if current_steering is None else current[i])
            speeds[i] = signed / self.wheel_radius
        return steering, speeds

    def _measured_contact_velocities(self, steering, speeds):
        steering = np.asarray(steering, dtype=float)
        linear = np.asarray(speeds, dtype=float) * self.wheel_radius
        return np.stack((linear * np.cos(steering), linear * np.sin(steering)), axis=1)   # (4, 2)

    def forward_least_squares(self, steering, speeds):
        """Encoder readings -> body velocity (x_dot, y_dot, theta_dot) by least squares over all 8 rows."""
        measured = self._measured_contact_velocities(steering, speeds).reshape(8)
        xi, _, _, _ = np.linalg.lstsq(self._velocity_matrix, measured, rcond=None)
        return tuple(float(v) for v in xi)

    def forward(self, steering, speeds):
        """The closed form of ``forward_least_squares`` for the cross.

        The cross makes the normal matrix diagonal (diag(4, 4, 4 a^2)), so the linear velocities are
        the means of the contact velocities and theta_dot is
        (vy_front - vy_rear + vx_right - vx_left) / (4 a).
        """
        (fx, fy), (bx, by), (lx, ly), (rx, ry) = self._measured_contact_velocities(steering, speeds)
        x_dot = 0.25 * (fx + bx + lx + rx)
        y_dot = 0.25 * (fy + by + ly + ry)
        theta_dot = (fy - by + rx - lx) / (4.0 * self.half_span)
        return float(x_dot), float(y_dot), float(theta_dot)
