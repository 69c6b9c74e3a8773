"""The ``Param`` specs as ROS 2 parameters: declared with descriptors (type, description, range, the choices
of a ``one_of``), read once and validated exactly as on ROS 1 (``Param.convert``: the same conversions and
the same messages), and every later change validated by the spec too.

``declare(node, specs, dynamic=())`` returns the validated values (name -> value) or raises ParamError. A
start-up value the descriptor's type or range refuses is read again untyped and judged by the spec, so
that ``-p rate:=100`` (an integer) is taken for a float parameter as ``~rate: 100`` is on ROS 1, and a
refused value gets the spec's own message. Parameters not in ``dynamic`` are read-only: the nodes read
them once.
"""
import math

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, ParameterType, SetParametersResult
from rclpy.exceptions import ParameterException

from tutorial_controller.params import ParamError


INT64_MAX = 2 ** 63 - 1


def descriptor(spec, read_only=True):
    types = {float: ParameterType.PARAMETER_DOUBLE, int: ParameterType.PARAMETER_INTEGER,
             bool: ParameterType.PARAMETER_BOOL, str: ParameterType.PARAMETER_STRING,
             list: ParameterType.PARAMETER_DOUBLE_ARRAY}
    if spec.kind not in types:
        raise TypeError('~%s: no ROS 2 parameter type for %s' % (spec.name, spec.kind.__name__))
    d = ParameterDescriptor(name=spec.name, type=types[spec.kind], description=spec.doc, read_only=read_only)
    bounds = spec.bounds
    if bounds is not None and spec.kind is float:
        d.floating_point_range = [FloatingPointRange(from_value=float(bounds[0]), to_value=float(bounds[1]))]
    elif bounds is not None and spec.kind is int:
        low, high = (int(b) if math.isfinite(b) else (INT64_MAX if b > 0 else -INT64_MAX) for b in bounds)
        d.integer_range = [IntegerRange(from_value=low, to_value=high)]
    choices = getattr(spec.check, 'choices', None)
    if choices:
        d.additional_constraints = 'one of: %s' % ', '.join(map(str, choices))
    return d


def declare(node, specs, dynamic=()):
    values = {}
    for spec in specs:
        typed = descriptor(spec, read_only=spec.name not in dynamic)
        try:
            value = node.declare_parameter(spec.name, spec.default, typed).value
        except ParameterException:
            raw = node.declare_parameter(spec.name, spec.default, ParameterDescriptor(dynamic_typing=True)).value
            value = spec.convert(raw)     # ParamError with the spec's message, or the value converted
            node.undeclare_parameter(spec.name)
            node.declare_parameter(spec.name, value, typed, ignore_override=True)
        values[spec.name] = spec.convert(_plain(value))
    by_name = {spec.name: spec for spec in specs}
    node.add_on_set_parameters_callback(lambda parameters: _check_change(by_name, parameters))
    return values


def _plain(value):
    """An rclpy array parameter (array.array) as a list, as the specs and ROS 1 have it."""
    return list(value) if hasattr(value, 'tolist') or type(value).__name__ == 'array' else value


def _check_change(by_name, parameters):
    for parameter in parameters:
        spec = by_name.get(parameter.name)
        if spec is None:
            continue
        try:
            spec.convert(_plain(parameter.value))
        except ParamError as error:
            return SetParametersResult(successful=False, reason=str(error))
    return SetParametersResult(successful=True)
