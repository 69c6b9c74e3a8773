"""One source of truth per parameter: the ``Param`` specs. The nodes' ``:ROS Parameters:`` docstring blocks
(the rospy nodes' and the rclpy nodes'), the docs' parameter tables and cfg/Pid.cfg are checked against them:
every spec is documented, nothing documented is missing from the specs, and every default written down is
the spec's. rclpy is not installed here: a ROS 2 module is read as its pure part (``pure_namespace``).
"""
import ast
import importlib
import math
import os
import re

import pytest

from tutorial_controller.fuzzy import load_definition, package_definition_path

ROOT = os.path.join(os.path.dirname(__file__), '..', '..')


def fuzzy_node_specs(servo_params):
    from tutorial_controller.servo.control import with_command_mode
    from tutorial_controller.servo.fuzzy_settings import DEFINITION_PARAMS, law_params
    definition = load_definition(package_definition_path('servo'))
    return DEFINITION_PARAMS + law_params(definition) + with_command_mode(servo_params, 'position')


NODES = {   # module -> its specs
    'tutorial_controller.ros1.servo.server': lambda m: m.SERVO_PARAMS,
    'tutorial_controller.ros1.servo.pid_node': lambda m: m.NODE_PARAMS,
    'tutorial_controller.ros1.servo.fuzzy_node': lambda m: fuzzy_node_specs(m.SERVO_PARAMS),
    'tutorial_controller.ros1.servo.client': lambda m: importlib.import_module(
        'tutorial_controller.ros1.goal_client').CLIENT_PARAMS,
    'tutorial_controller.ros1.goal_client': lambda m: m.CLIENT_PARAMS,
    'tutorial_controller.ros1.air2.server': lambda m: m.SERVER_PARAMS,
    'tutorial_controller.ros1.air2.odometry_node': lambda m: m.PARAMS,
    'tutorial_controller.ros1.air2.sim_node': lambda m: m.PARAMS,
    'tutorial_controller.ros1.servo.sim_node': lambda m: m.PARAMS,
    'tutorial_controller.lab.air2_experiment': lambda m: m.PARAMS,
    'tutorial_controller.ros1.dashboard.node': lambda m: m.PARAMS,
    'tutorial_controller.ros1.foxglove_bridge': lambda m: m.PARAMS,
}
TYPE_PREFIX = re.compile(r'^(float|str|int|bool|dict|list|\[float, float\])\s*(,\s*|$)')
MENTION = re.compile(r'``~([\w.]+)``(?:\s*\(([^()]*(?:\([^()]*\)[^()]*)*)\))?')


def parameters_block(doc):
    start = doc.index(':ROS Parameters:')
    rest = doc[start + len(':ROS Parameters:'):]
    end = re.search(r'\n:[A-Z][A-Za-z ]+:|\n\S', rest)
    return rest[:end.start()] if end else rest


def written_value(text):
    """The default as written in a doc (``1.5``, ``'clamp'``, ``[-pi, pi]``, ``0.05 m``, ``false``), or
    None when the text describes it in words."""
    text = TYPE_PREFIX.sub('', text.strip()).strip().strip('`')
    if not text:
        return None
    for candidate in (text, text.split()[0], text.split(':')[0]):
        candidate = candidate.rstrip(',;')
        lowered = {'true': 'True', 'false': 'False'}.get(candidate, candidate)
        try:
            return ast.literal_eval(re.sub(r'\bpi\b', repr(math.pi), lowered))
        except (ValueError, SyntaxError):
            continue
    return None


def same(written, default):
    if isinstance(default, bool) or isinstance(written, (str, bool)):
        return written == default
    if isinstance(default, (int, float)) and isinstance(written, (int, float)):
        return math.isclose(written, default, rel_tol=1e-9, abs_tol=1e-12)
    if isinstance(default, (list, tuple)) and isinstance(written, (list, tuple)):
        return len(written) == len(default) and all(same(w, d) for w, d in zip(written, default))
    return written == default


def check_mentions(text, specs, where):
    by_name = {spec.name: spec for spec in specs}
    mentioned, problems = set(), []
    for name, value_text in MENTION.findall(text):
        mentioned.add(name)
        if name not in by_name:
            problems.append('%s documents ~%s, which is no parameter of it' % (where, name))
            continue
        written = written_value(value_text) if value_text else None
        if written is not None and not same(written, by_name[name].default):
            problems.append('%s: ~%s documented as %r, the spec says %r' % (where, name, written,
                                                                          by_name[name].default))
    problems += ['%s: ~%s is not documented' % (where, name) for name in sorted(set(by_name) - mentioned)]
    return problems


@pytest.mark.parametrize('module_name', sorted(NODES))
def test_docstring_matches_the_specs(module_name):
    module = importlib.import_module(module_name)
    assert check_mentions(parameters_block(module.__doc__), NODES[module_name](module), module_name) == []


def pure_namespace(module_name):
    """What a module's top level makes without its middleware: its docstring (``__doc__``, with what the
    module appends to it) and the names it binds, every top-level statement but the classes run in turn,
    those that need a module not installed here (rclpy, the ROS 2 messages) and whatever uses their names
    left out. The specs a ROS 2 node declares so come from the node's own code."""
    path = os.path.join(ROOT, 'src', *module_name.split('.')) + '.py'
    tree = ast.parse(open(path).read(), path)
    namespace = {'__name__': module_name, '__doc__': ast.get_docstring(tree, clean=False)}
    for statement in tree.body[1:]:
        if isinstance(statement, ast.ClassDef):
            continue
        try:
            exec(compile(ast.Module([statement], type_ignores=[]), path, 'exec'), namespace)
        except (ImportError, NameError):
            continue
    return namespace


def ros2_client_specs(namespace):
    return pure_namespace('tutorial_controller.ros2.goal_client')['CLIENT_PARAMS']


ROS2_NODES = {   # module -> {label of its block's section (None: the whole block): the specs it declares}
    'tutorial_controller.ros2.servo.server': {
        'PID:': lambda ns: ns['PID_PARAMS'] + ns['SERVO_PARAMS'],
        'Fuzzy:': lambda ns: fuzzy_node_specs(ns['SERVO_PARAMS'])},
    'tutorial_controller.ros2.servo.sim_node': {None: lambda ns: ns['PARAMS']},
    'tutorial_controller.ros2.servo.client': {None: ros2_client_specs},
    'tutorial_controller.ros2.goal_client': {None: lambda ns: ns['CLIENT_PARAMS']},
    'tutorial_controller.ros2.air2.server': {None: lambda ns: ns['NODE_PARAMS']},
    'tutorial_controller.ros2.air2.odometry_node': {None: lambda ns: ns['PARAMS']},
    'tutorial_controller.ros2.air2.sim_node': {None: lambda ns: ns['PARAMS']},
    'tutorial_controller.ros2.air2.client': {None: ros2_client_specs},
    'tutorial_controller.ros2.recorder': {None: lambda ns: ns['PARAMS']},
    'tutorial_controller.ros2.foxglove_bridge': {None: lambda ns: ns['PARAMS']},
    'tutorial_controller.ros2.dashboard.node': {None: lambda ns: ns['PARAMS']},
}


def section(block, label, labels):
    """The lines of ``block`` before its first section label, and those of section ``label`` (a line that
    starts with it, up to the next label's line)."""
    if label is None:
        return block
    starts = re.compile(r'^\s*(%s)' % '|'.join(re.escape(other) for other in labels), re.M)
    marks = list(starts.finditer(block))
    common = block[:marks[0].start()] if marks else block
    for i, mark in enumerate(marks):
        if mark.group(1) == label:
            return common + block[mark.start():marks[i + 1].start() if i + 1 < len(marks) else len(block)]
    raise AssertionError('no section %s' % label)


@pytest.mark.parametrize('module_name', sorted(ROS2_NODES))
def test_ros2_docstring_matches_the_specs(module_name):
    namespace = pure_namespace(module_name)
    block = parameters_block(namespace['__doc__'])
    problems = []
    for label, specs in ROS2_NODES[module_name].items():
        where = module_name + (' ' + label.rstrip(':') if label else '')
        problems += check_mentions(section(block, label, [l for l in ROS2_NODES[module_name] if l]),
                                   specs(namespace), where)
    assert problems == []


def test_every_ros2_node_is_checked():
    folder = os.path.join(ROOT, 'src', 'tutorial_controller', 'ros2')
    nodes = set()
    for directory, _, files in os.walk(folder):
        for name in files:
            text = open(os.path.join(directory, name)).read() if name.endswith('.py') else ''
            if re.search(r'^\s*(\w+ = )?(declare\(node|run_simulator\(|run_client\()', text, re.M) or \
                    ':ROS Parameters:' in text:
                relative = os.path.relpath(os.path.join(directory, name[:-3]), os.path.join(ROOT, 'src'))
                nodes.add(relative.replace(os.sep, '.'))
    # ros2.params declares whatever it is given; ros2.simulator is the sims' main(), each sim is checked
    assert nodes - {'tutorial_controller.ros2.params', 'tutorial_controller.ros2.simulator'} == set(ROS2_NODES)


def test_the_check_fires():
    from tutorial_controller.params import Param
    specs = [Param('rate', 100.0), Param('mode', 'velocity', str)]
    text = "``~rate`` (float, 50.0): Hz.\n    ``~gone`` (1): removed."
    assert check_mentions(text, specs, 'x') == [
        'x: ~rate documented as 50.0, the spec says 100.0', 'x documents ~gone, which is no parameter of it',
        'x: ~mode is not documented']


def docs_table(page):
    """The parameter table of ``docs/<page>`` (rows ``| `~name` | default | ...``) as docstring mentions."""
    text = open(os.path.join(ROOT, 'docs', page)).read()
    rows = re.findall(r'^\| `~(\w+)` \| ([^|]*) \|', text, re.M)
    return '\n'.join('``~%s`` (%s)' % (name, value.strip()) for name, value in rows)


def test_servo_sim_docs_table_matches_the_specs():
    from tutorial_controller.ros1.servo.sim_node import PARAMS
    assert check_mentions(docs_table('servo_sim.md'), PARAMS, 'docs/servo_sim.md') == []


def test_pid_docs_table_matches_the_specs():
    from tutorial_controller.ros1.servo.pid_node import NODE_PARAMS
    assert check_mentions(docs_table('pid.md'), NODE_PARAMS, 'docs/pid.md') == []


def test_dashboard_docs_table_matches_the_specs():
    from tutorial_controller.ros1.dashboard.node import PARAMS
    text = open(os.path.join(ROOT, 'docs', 'dashboard.md')).read()
    rows = re.findall(r'^\| `~(\w+)` \| ([^|]*) \|', text, re.M)
    table = '\n'.join('``~%s`` (%s)' % (name, value.strip()) for name, value in rows)
    assert check_mentions(table, PARAMS, 'docs/dashboard.md') == []


def test_pid_cfg_defaults_and_bounds_are_the_specs():
    from tutorial_controller.ros1.servo.pid_node import NODE_PARAMS
    from tutorial_controller.servo.pid_params import GAIN_MAX
    specs = {spec.name: spec for spec in NODE_PARAMS}
    text = open(os.path.join(ROOT, 'cfg', 'Pid.cfg')).read()
    entries = re.findall(r'gen\.add\("(\w+)",\s*double_t,\s*0,\s*"[^"]*",\s*([-\d.e]+),\s*([-\d.e]+),\s*([-\d.e]+)\)',
                         text)
    assert sorted(name for name, *_ in entries) == ['kd', 'ki', 'kp']
    for name, default, low, high in entries:
        assert float(default) == specs[name].default, name
        assert (float(low), float(high)) == (0.0, GAIN_MAX), name
        assert specs[name].check(float(high)) is None and specs[name].check(float(high) * 1.01) is not None


def test_air2_server_runs_the_tuned_gains_by_default():
    import yaml
    from tutorial_controller.ros1.air2.server import SERVER_PARAMS
    from tutorial_controller.resources import package_file
    with open(package_file('config', 'air2_control.yaml')) as config:
        tuned = yaml.safe_load(config)['gains']
    default = {spec.name: spec.default for spec in SERVER_PARAMS}['gains']
    assert default == tuned and default['orientation']['wheel'] == 0.004
