"""The switcher (MUX) of the chapter's Fig. 21: which motion controller a goal xi_G calls for.

Pure (no rospy). A goal is checked first (finite, within the robot's speed limits), then classified:

- ``linear``: only linear velocities are commanded (|(x_dot, y_dot)| above ``linear_threshold``,
  |theta_dot| not above ``angular_threshold``);
- ``orientation``: only theta_dot is commanded;
- ``free``: both are;
- ``stop``: neither (a zero goal stops the wheels and holds the steering).
"""
import math

LINEAR, ORIENTATION, FREE, STOP = 'linear', 'orientation', 'free', 'stop'
MODES = (LINEAR, ORIENTATION, FREE, STOP)


class GoalError(ValueError):
    """A goal the robot cannot execute; the message is the abort reason."""


class Switcher(object):
    """Chooses the motion mode of a goal; thresholds in m/s and rad/s, limits likewise."""

    def __init__(self, linear_threshold, angular_threshold, max_linear_speed, max_angular_speed):
        for name, value in (('linear_threshold', linear_threshold), ('angular_threshold', angular_threshold),
                            ('max_linear_speed', max_linear_speed), ('max_angular_speed', max_angular_speed)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError('%s must be finite and > 0, got %r' % (name, value))
        if linear_threshold >= max_linear_speed or angular_threshold >= max_angular_speed:
            raise ValueError('thresholds must be below the speed limits')
        self.linear_threshold = float(linear_threshold)
        self.angular_threshold = float(angular_threshold)
        self.max_linear_speed = float(max_linear_speed)
        self.max_angular_speed = float(max_angular_speed)

    def check(self, x_dot, y_dot, theta_dot):
        """Raises GoalError with the reason when the goal is not finite or beyond the limits."""
        values = (x_dot, y_dot, theta_dot)
        if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in values):
            raise GoalError('goal (%r, %r, %r) is not finite' % values)
        speed = math.hypot(x_dot, y_dot)
        if speed > self.max_linear_speed:
            raise GoalError('linear speed %.4g m/s exceeds max_linear_speed %.4g m/s'
                            % (speed, self.max_linear_speed))
        if abs(theta_dot) > self.max_angular_speed:
            raise GoalError('|theta_dot| %.4g rad/s exceeds max_angular_speed %.4g rad/s'
                            % (abs(theta_dot), self.max_angular_speed))

    def select(self, x_dot, y_dot, theta_dot):
        """The mode for a goal (checked first: raises GoalError for a bad goal)."""
        self.check(x_dot, y_dot, theta_dot)
        moving = math.hypot(x_dot, y_dot) > self.linear_threshold
        turning = abs(theta_dot) > self.angular_threshold
        if moving and turning:
            return FREE
        if moving:
            return LINEAR
        if turning:
            return ORIENTATION
        return STOP
