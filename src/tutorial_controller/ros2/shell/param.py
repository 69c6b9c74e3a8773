"""``tutorial_ros2 param list|get|set|dump``: a node's parameters through its parameter services
(rclpy's ``AsyncParameterClient``), as ``ros2 param`` does: ``dump`` prints the params file layout
(``/node: ros__parameters: ...``) that ``--ros-args --params-file`` reads back; ``set`` gives the value the
parameter's declared type (``kp 2`` is the double 2.0) and prints the node's reason when it refuses.
"""
import threading

import yaml
from rcl_interfaces.msg import ParameterType
from rclpy.parameter import Parameter, parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient

from tutorial_controller.ros2.shell.fields import FieldError


SERVICE_WAIT_S = 10.0   # wall s for the node's parameter services
TYPE_NAMES = {ParameterType.PARAMETER_BOOL: 'Boolean', ParameterType.PARAMETER_INTEGER: 'Integer',
              ParameterType.PARAMETER_DOUBLE: 'Double', ParameterType.PARAMETER_STRING: 'String',
              ParameterType.PARAMETER_DOUBLE_ARRAY: 'Double array', ParameterType.PARAMETER_INTEGER_ARRAY: 'Integer array',
              ParameterType.PARAMETER_BOOL_ARRAY: 'Boolean array', ParameterType.PARAMETER_STRING_ARRAY: 'String array',
              ParameterType.PARAMETER_BYTE_ARRAY: 'Byte array'}


class Unreachable(RuntimeError):
    pass


def _client(node, name):
    client = AsyncParameterClient(node, name)
    if not client.wait_for_services(timeout_sec=SERVICE_WAIT_S):
        raise Unreachable('node %s not found (no parameter services within %g s)' % (name, SERVICE_WAIT_S))
    return client


def _answer(future, stop):
    done = threading.Event()
    future.add_done_callback(lambda _: done.set())
    while not done.wait(0.1):
        if stop.is_set():
            raise Unreachable('interrupted')
    return future.result()


def _values(client, names, stop):
    values = _answer(client.get_parameters(names), stop).values
    return {name: (value.type, parameter_value_to_python(value)) for name, value in zip(names, values)}


def _plain(value):
    return list(value) if isinstance(value, (list, tuple)) or hasattr(value, 'tolist') else value


def list_(node, args, stop):
    names = sorted(_answer(_client(node, args.node).list_parameters(), stop).result.names)
    print('%s:\n%s' % (args.node, '\n'.join('  ' + name for name in names)))
    return 0


def get(node, args, stop):
    kind, value = _values(_client(node, args.node), [args.name], stop)[args.name]
    if kind == ParameterType.PARAMETER_NOT_SET:
        print('Parameter not set.')
        return 1
    print('%s value is: %s' % (TYPE_NAMES.get(kind, 'Unknown'), _plain(value)))
    return 0


def set_(node, args, stop):
    try:
        value = yaml.safe_load(args.value)
    except yaml.YAMLError as error:
        raise FieldError('%s: not a YAML value: %s' % (args.name, ' '.join(str(error).split())))
    client = _client(node, args.node)
    descriptors = _answer(client.describe_parameters([args.name]), stop).descriptors
    declared = descriptors[0].type if descriptors else ParameterType.PARAMETER_NOT_SET
    if declared == ParameterType.PARAMETER_DOUBLE and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    if declared == ParameterType.PARAMETER_DOUBLE_ARRAY and isinstance(value, list):
        value = [float(v) if isinstance(v, int) and not isinstance(v, bool) else v for v in value]
    try:
        parameter = Parameter(args.name, value=value)
    except TypeError as error:
        raise FieldError('%s: %s' % (args.name, error))
    result = _answer(client.set_parameters([parameter]), stop).results[0]
    if result.successful:
        print('Set parameter successful')
        return 0
    print('Setting parameter failed: %s' % result.reason)
    return 1


def dump(node, args, stop):
    client = _client(node, args.node)
    names = sorted(_answer(client.list_parameters(), stop).result.names)
    values = {name: _plain(value) for name, (_, value) in _values(client, names, stop).items()}
    nested = {}
    for name in names:   # a dotted name (AIR-2's gains.linear.wheel) as the params file nests it
        *path, leaf = name.split('.')
        place = nested
        for part in path:
            place = place.setdefault(part, {})
        place[leaf] = values[name]
    full = args.node if args.node.startswith('/') else '/' + args.node
    print(yaml.safe_dump({full: {'ros__parameters': nested}}, default_flow_style=False, sort_keys=False).rstrip())
    return 0


def add_commands(commands):
    param = commands.add_parser('param', help='a node\'s parameters (ros2 param)').add_subparsers(
        dest='verb', required=True)
    for verb, run, doc in (('list', list_, 'the names'), ('dump', dump, 'every value, as a params file')):
        p = param.add_parser(verb, help=doc)
        p.add_argument('node', help='e.g. /TutorialServer')
        p.set_defaults(run=run)
    g = param.add_parser('get', help='one value')
    g.add_argument('node')
    g.add_argument('name')
    g.set_defaults(run=get)
    s = param.add_parser('set', help='set one value (the PID\'s kp, ki, kd are live)')
    s.add_argument('node')
    s.add_argument('name')
    s.add_argument('value', help='YAML: 2.0, true, [-1.0, 1.0], text')
    s.set_defaults(run=set_)
