"""Message types by name on rclpy, as the graph tells them (``pkg/msg/Name``, ``pkg/action/<Action>_<Part>``):
their Python classes, their type hashes, and a message as plain fields."""
import importlib


def message_class(typename):
    """The Python class of ``pkg/msg/Name`` or ``pkg/action/<Action>_<Part>``."""
    package, kind, name = typename.split('/')
    module = importlib.import_module('%s.%s' % (package, kind))
    if kind == 'action':
        action, _, part = name.rpartition('_')
        return getattr(getattr(module, action).Impl, part)
    return getattr(module, name)


def type_hash_text(info):
    """``RIHS01_...`` of a ``TopicEndpointInfo``, or '' when rclpy does not tell it."""
    value = getattr(info, 'topic_type_hash', None)
    text = str(value) if value is not None else ''
    return text if text.startswith('RIHS01_') else ''


def fields(msg):
    """A message as a dict of its fields (nested messages as dicts)."""
    if not hasattr(msg, 'get_fields_and_field_types'):
        return msg
    return {name: fields(getattr(msg, name)) for name in msg.get_fields_and_field_types()}
