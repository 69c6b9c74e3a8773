"""Messages from the shell and back: a type named as ros2cli names it (``std_msgs/msg/Float64``, or
``std_msgs/Float64``; ``tutorial_controller_interfaces/action/Tutorial``), a message filled from YAML text
(``"{data: 1.0}"``, ``"data: 1.0"``, ``"{linear: {x: 0.05}}"``) with every field and value checked against the
message's own field types, and a message as YAML text (what ``echo`` prints). A bad type, field or value is
a ``FieldError`` naming it (the command's exit status 2).
"""
import importlib
import re

import yaml


class FieldError(ValueError):
    pass


INTEGER_RANGES = {'int8': (-2 ** 7, 2 ** 7 - 1), 'uint8': (0, 2 ** 8 - 1), 'int16': (-2 ** 15, 2 ** 15 - 1),
                  'uint16': (0, 2 ** 16 - 1), 'int32': (-2 ** 31, 2 ** 31 - 1), 'uint32': (0, 2 ** 32 - 1),
                  'int64': (-2 ** 63, 2 ** 63 - 1), 'uint64': (0, 2 ** 64 - 1), 'byte': (0, 255),
                  'octet': (0, 255), 'char': (0, 255)}
FLOATS = ('float', 'double', 'long double')
STRING = re.compile(r'^w?string(<=\d+)?$')
SEQUENCE = re.compile(r'^sequence<(.+?)(, ?(\d+))?>$')
ARRAY = re.compile(r'^(.+)\[(\d+)\]$')


def interface_class(name, kind='msg'):
    """The class of ``pkg/kind/Name`` (or ``pkg/Name``), ``kind`` 'msg' or 'action'."""
    parts = name.strip('/').split('/')
    if len(parts) == 2:
        parts.insert(1, kind)
    if len(parts) != 3 or parts[1] != kind or not all(parts):
        raise FieldError('%r is not a %s type (expected package/%s/Name)' % (name, kind, kind))
    try:
        module = importlib.import_module('%s.%s' % (parts[0], kind))
    except ImportError:
        raise FieldError('no %s package %r here (is its workspace sourced?)' % (kind, parts[0]))
    try:
        return getattr(module, parts[2])
    except AttributeError:
        raise FieldError('%s has no %s %r' % (parts[0], kind, parts[2]))


def type_name(cls):
    """``pkg/msg/Name`` of a message class."""
    module = cls.__module__.split('.')
    return '%s/%s/%s' % (module[0], module[1], cls.__name__)


def from_text(cls, text):
    """A ``cls`` message from YAML text ('' or '{}': every field its default)."""
    try:
        values = yaml.safe_load(text) if text.strip() else {}
    except yaml.YAMLError as error:
        raise FieldError('not YAML: %s' % ' '.join(str(error).split()))
    return fill(cls(), values, type_name(cls))


def fill(msg, values, where):
    if values is None:
        return msg
    if not isinstance(values, dict):
        raise FieldError('%s: expected a mapping of its fields, got %r' % (where, values))
    types = msg.get_fields_and_field_types()
    for name, value in values.items():
        if name not in types:
            raise FieldError('%s has no field %r (it has: %s)' % (where, name, ', '.join(types) or 'none'))
        slot = msg.SLOT_TYPES[list(types).index(name)]
        setattr(msg, name, _value(getattr(msg, name), types[name], slot, value, '%s.%s' % (where, name)))
    return msg


def _value(current, field_type, slot, value, where):
    sequence, array = SEQUENCE.match(field_type), ARRAY.match(field_type)
    if sequence or array:
        element_type = (sequence or array).group(1)
        bound = sequence.group(3) if sequence else array.group(2)
        if not isinstance(value, list):
            raise FieldError('%s: expected a list, got %r' % (where, value))
        if array and len(value) != int(bound):
            raise FieldError('%s: expected %s values, got %d' % (where, bound, len(value)))
        if sequence and bound and len(value) > int(bound):
            raise FieldError('%s: at most %s values, got %d' % (where, bound, len(value)))
        element_slot = slot.value_type
        return [_value(None, element_type, element_slot, v, '%s[%d]' % (where, i)) for i, v in enumerate(value)]
    if field_type in FLOATS:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise FieldError('%s: expected a number, got %r' % (where, value))
        return float(value)
    if field_type in INTEGER_RANGES:
        low, high = INTEGER_RANGES[field_type]
        if isinstance(value, bool) or not isinstance(value, int):
            raise FieldError('%s: expected an integer, got %r' % (where, value))
        if not low <= value <= high:
            raise FieldError('%s: %d is outside %s [%d, %d]' % (where, value, field_type, low, high))
        return value
    if field_type == 'boolean':
        if not isinstance(value, bool):
            raise FieldError('%s: expected true or false, got %r' % (where, value))
        return value
    if STRING.match(field_type):
        if not isinstance(value, str):
            raise FieldError('%s: expected a string, got %r (quote it)' % (where, value))
        return value
    # a nested message: its class from the field's own type
    cls = type(current) if current is not None else _nested_class(slot)
    return fill(cls(), value, where)


def _nested_class(slot):
    return getattr(importlib.import_module('.'.join(slot.namespaces)), slot.name)


def to_plain(msg):
    """A message as plain Python values (mappings, lists, numbers, strings), in its fields' order."""
    if hasattr(msg, 'get_fields_and_field_types'):
        return {name: to_plain(getattr(msg, name)) for name in msg.get_fields_and_field_types()}
    if isinstance(msg, (list, tuple)) or hasattr(msg, 'tolist'):
        return [to_plain(v) for v in (msg.tolist() if hasattr(msg, 'tolist') else msg)]
    return msg


def to_text(msg):
    """A message as YAML, one field a line (as ``ros2 topic echo`` prints it)."""
    return yaml.safe_dump(to_plain(msg), default_flow_style=False, sort_keys=False).rstrip('\n')
