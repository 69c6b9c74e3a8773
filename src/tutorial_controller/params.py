"""Private-parameter specs: read once at start, validated, with a clear error for nonsense.

The validation is pure (no rospy) so it is unit-tested without a master; ``ros1.node.read_private`` is
the one place that touches the parameter server.
"""
import math

from tutorial_controller.control.realtime import PRIORITY_MAX


BAD_PARAMETER_EXIT = 2   # every node's exit status for a parameter it cannot run with (as for a usage error)


class ParamError(ValueError):
    """A parameter has a value the node cannot run with."""


class Param(object):
    """One private parameter: its default, its type and an optional check.

    ``check`` takes the converted value and returns None when it is fine, or a sentence saying what is
    wrong with it. ``default`` may be a ``Lazy(function)``: read from a file, say, the first time it is
    asked for, not when the spec is made (at import).
    """

    def __init__(self, name, default, kind=float, check=None, doc=''):
        self.name, self._default, self.kind, self.check, self.doc = name, default, kind, check, doc

    @property
    def default(self):
        if isinstance(self._default, Lazy):
            self._default = self._default.function()
        return self._default

    @property
    def bounds(self):
        """(low, high), inclusive: the smallest closed range holding every value the check accepts (for a
        middleware that declares ranges: ROS 2's descriptors), or None when the check states none. The
        check stays the judge (``positive`` is (0, inf) here, and 0 still fails it)."""
        return getattr(self.check, 'bounds', None)

    def convert(self, value):
        try:
            if self.kind is bool:
                if isinstance(value, str):
                    raise ValueError
                converted = bool(value)
            elif self.kind is float:
                if isinstance(value, bool):
                    raise ValueError
                converted = float(value)
            else:
                converted = self.kind(value)
        except (TypeError, ValueError):
            raise ParamError('~%s: expected %s, got %r' % (self.name, self.kind.__name__, value))
        if self.kind is float and not math.isfinite(converted):
            raise ParamError('~%s: must be finite, got %r' % (self.name, value))
        if self.check is not None:
            problem = self.check(converted)
            if problem:
                raise ParamError('~%s = %r: %s' % (self.name, value, problem))
        return converted


class Lazy(object):
    """A default computed when it is first asked for."""

    def __init__(self, function):
        self.function = function


def documented(specs):
    """The ``:ROS Parameters:`` lines of ``specs`` for a module docstring, one a spec: ``~name``, its default
    and its meaning (``~`` marks a node's own parameter on both middlewares, as the ParamError lines do)."""
    return ''.join('\n    ``~%s`` (default %r): %s' % (spec.name, spec.default, spec.doc) for spec in specs)


def validate(specs, raw):
    """Converts and checks ``raw`` (name -> value, missing names take their default); returns a dict."""
    return {spec.name: spec.convert(raw.get(spec.name, spec.default)) for spec in specs}


# Reusable checks; a ``bounds`` attribute on a check gives ``Param.bounds``
def positive(value):
    return None if value > 0 else 'must be > 0'


def non_negative(value):
    return None if value >= 0 else 'must be >= 0'


positive.bounds = non_negative.bounds = (0, math.inf)


def within(low, high):
    def check(value):
        return None if low <= value <= high else 'must be within [%g, %g]' % (low, high)
    check.bounds = (low, high)
    return check


def one_of(*choices):
    def check(value):
        return None if value in choices else 'must be one of %s' % ', '.join(map(str, choices))
    check.choices = choices
    return check


def ordered_limits(low, high, low_name='output_min', high_name='output_max'):
    """The one check of a lower and an upper limit given as two parameters: ParamError unless low < high."""
    if not low < high:
        raise ParamError('~%s (%r) must be < ~%s (%r)' % (low_name, low, high_name, high))


def ordered_pair(value):
    """A [low, high] list with low < high."""
    try:
        low, high = (float(v) for v in value)
    except (TypeError, ValueError):
        return 'must be a list [low, high]'
    if not (math.isfinite(low) and math.isfinite(high)) or low >= high:
        return 'must be [low, high] with finite low < high'
    return None


def boolean(value):
    return None if isinstance(value, bool) else 'must be true or false'


# Every node that uses its middleware's private internals (``ros1.tuning``, ``ros2.tuning``) has this switch.
TUNING_PARAM = Param('transport_tuning', True, bool, boolean,
                     "the middleware's private internals where this node uses them; false: public API only")


def priority_param(whose):
    """The ``~realtime_priority`` spec of a node (servers and simulators): ``whose`` threads, for its doc."""
    return Param('realtime_priority', 0, int, within(0, PRIORITY_MAX),
                 "SCHED_RR priority of %s threads (1-99; needs CAP_SYS_NICE or an rtprio limit); "
                 '0: normal scheduling' % whose)
