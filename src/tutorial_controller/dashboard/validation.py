"""What the page may ask for, checked before anything is sent (pure, no rospy).

Every check is the server's own (``servo.control.goal_problem``, the AIR-2 ``Switcher``, the ranges the
dynamic_reconfigure server describes), so nothing leaves the dashboard that the server would reject. A
problem raises ``InputError`` whose text is shown on the page. ``RateLimit`` turns a flood of clicks into a
message instead of a flood of goals.
"""
import math
import time

from tutorial_controller.air2.switcher import GoalError
from tutorial_controller.servo.control import goal_problem


class InputError(ValueError):
    """Input from the page that is not sent; the text says why."""


def number(value, what):
    """A finite float from the page's text (or number)."""
    if isinstance(value, bool) or value is None:
        raise InputError('%s: %r is not a number' % (what, value))
    if isinstance(value, str):
        text = value.strip()
        if not text:
            raise InputError('%s: empty; type a number' % what)
        try:
            value = float(text)
        except ValueError:
            raise InputError('%s: %r is not a number' % (what, text))
    elif not isinstance(value, (int, float)):
        raise InputError('%s: %r is not a number' % (what, value))
    if not math.isfinite(value):
        raise InputError('%s: %r is not a finite number' % (what, value))
    return float(value)


def setpoint(value, position_limits):
    """The servo goal's position (rad) within the server's ``~position_limits``."""
    position = number(value, 'set-point')
    problem = goal_problem(position, position_limits)
    if problem:
        raise InputError(problem)
    return position


def gain(name, value, ranges):
    """(name, value) of a gain the reconfigure server has, within its range; ``ranges``: name -> (min, max)."""
    if name not in ranges:
        raise InputError('unknown gain %r (the server has %s)' % (name, ', '.join(sorted(ranges)) or 'none'))
    result = number(value, name)
    low, high = ranges[name]
    if not low <= result <= high:
        raise InputError('%s %g is outside the server\'s range [%g, %g]' % (name, result, low, high))
    return name, result


def cmd_vel(x_dot, y_dot, theta_dot, switcher):
    """(x_dot, y_dot, theta_dot) that AIR-2's server takes: finite, within its speed limits."""
    values = (number(x_dot, 'x_dot'), number(y_dot, 'y_dot'), number(theta_dot, 'theta_dot'))
    try:
        switcher.check(*values)
    except GoalError as error:
        raise InputError(str(error))
    return values


class RateLimit(object):
    """At most ``count`` requests in any ``period`` seconds (wall clock: a person's clicks, not ROS time)."""

    def __init__(self, count=5, period=1.0, clock=time.monotonic):
        self.count, self.period, self._clock = count, period, clock
        self._times = []

    def check(self, what):
        """Raises InputError when one more request would exceed the limit, else counts it."""
        now = self._clock()
        self._times = [t for t in self._times if now - t < self.period]
        if len(self._times) >= self.count:
            raise InputError('%s ignored: at most %d a second; wait a moment' % (what, self.count))
        self._times.append(now)
