"""The package's layering, read from its imports (no master, nothing imported: the sources are parsed).

The folder tells the layer:
- ``ros1/`` is everything on rospy, ``ros2/`` everything on rclpy (``MIDDLEWARE``); ``lab/`` holds the demos,
  benches and experiments; every other module of the package is pure;
- a pure module imports neither ROS 1's client libraries (rospy, actionlib ...) nor ROS 2's (rclpy ...), nor
  anything of the package that does (checked on the closure of its package imports), nor a middleware
  folder or ``lab/``;
- ``ros2/`` reaches no ROS 1 library and ``ros1/`` no ROS 2 one; neither imports the other, nor ``lab/``;
- nothing outside ``lab/`` imports ``lab/``;
- outside ``lab/``, a middleware library is imported at the top of a module, never inside a function;
- there is no import cycle among the package's modules;
- at most ``FLAT_MOST`` modules sit flat at the top of the package (every other one in the folder of its layer).
Each rule is also shown to fire on a deliberately bad import graph (the ``*_fires`` tests).
"""
import ast
import os

import pytest

ROOT = os.path.join(os.path.dirname(__file__), '..', '..', 'src')
PACKAGE = 'tutorial_controller'

# the folders of the middleware adapters: which libraries each may use, and which it may not
MIDDLEWARE = {'ros1': 'ROS 1', 'ros2': 'ROS 2'}
LAB = 'lab'
ROS1 = ('rospy', 'actionlib', 'dynamic_reconfigure', 'rosgraph', 'rosnode', 'roslaunch', 'rospkg_ros')
ROS2 = ('rclpy', 'rcl_interfaces', 'builtin_interfaces', 'ament_index_python', 'rosidl_runtime_py',
        'tutorial_controller_interfaces')
# the package's own top level: shared by every layer, so only what every layer needs
FLAT_MOST = 4
# generated at build time (messages, dynamic_reconfigure), not sources of this tree
GENERATED = ('tutorial_controller.msg', 'tutorial_controller.cfg')


def module_files():
    files = {}
    base = os.path.join(ROOT, PACKAGE)
    for folder, _, names in os.walk(base):
        for name in names:
            if name.endswith('.py'):
                path = os.path.join(folder, name)
                rel = os.path.relpath(path, ROOT)[:-3].replace(os.sep, '.')
                files[rel[:-len('.__init__')] if rel.endswith('.__init__') else rel] = path
    return files


def imports_of(path, module, is_package):
    """Absolute names of what a source file imports, function-level imports included."""
    tree = ast.parse(open(path).read(), path)
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = module.split('.') if is_package else module.split('.')[:-1]
                parts = parts[:len(parts) - (node.level - 1)]
                base = '.'.join(parts + ([node.module] if node.module else []))
            else:
                base = node.module
            # ``from pkg import sub`` depends on the module ``pkg.sub`` when there is one, else on ``pkg``
            names.update('%s.%s' % (base, alias.name) for alias in node.names)
    return names


def import_graph():
    """module -> set of package modules it imports; module -> set of external top-level names."""
    files = module_files()
    internal, external = {}, {}
    for module, path in files.items():
        is_package = path.endswith('__init__.py')
        deps, outside = set(), set()
        for name in imports_of(path, module, is_package):
            if name.startswith(PACKAGE + '.') or name == PACKAGE:
                if name.startswith(GENERATED):
                    continue
                while name not in files and '.' in name:   # 'pkg.mod.Class' -> 'pkg.mod'
                    name = name.rsplit('.', 1)[0]
                # a module's own ancestor packages are imported before it anyway: not an edge of a cycle
                if name in files and name != module and name != PACKAGE and not module.startswith(name + '.'):
                    deps.add(name)
            else:
                outside.add(name.split('.')[0])
        internal[module], external[module] = deps, outside
    return internal, external


def closure(graph, start):
    seen, todo = set(), [start]
    while todo:
        for dep in graph.get(todo.pop(), ()):
            if dep not in seen:
                seen.add(dep)
                todo.append(dep)
    return seen


def in_layer(module, layer):
    prefix = '%s.%s' % (PACKAGE, layer)
    return module == prefix or module.startswith(prefix + '.')


def reaches(internal, external, module, libraries):
    """(library, through which module) for each of ``libraries`` that ``module`` imports, itself or on
    the closure of its package imports."""
    return [(hit, reached) for reached in sorted({module} | closure(internal, module))
            for hit in sorted(set(external[reached]) & set(libraries))]


def layer_of(module):
    """'ros1', 'ros2', 'lab' or 'pure': the folder a module sits in."""
    for layer in list(MIDDLEWARE) + [LAB]:
        if in_layer(module, layer):
            return layer
    return 'pure'


def pure_violations(internal, external):
    bad = []
    for module in internal:
        if layer_of(module) != 'pure':
            continue
        for hit, reached in reaches(internal, external, module, ROS1 + ROS2):
            bad.append('%s reaches %s through %s' % (module, hit, reached))
    return bad


def middleware_violations(internal, external):
    """ROS 2 code reaching a ROS 1 library, ROS 1 code reaching a ROS 2 one."""
    bad = []
    for module in internal:
        layer = layer_of(module)
        if layer not in MIDDLEWARE:
            continue
        forbidden = ROS1 if layer == 'ros2' else ROS2
        for hit, reached in reaches(internal, external, module, forbidden):
            bad.append('%s (%s) reaches %s through %s' % (module, MIDDLEWARE[layer], hit, reached))
    return bad


def layer_violations(internal):
    """A pure module importing a middleware folder or lab/, a middleware folder importing the other one or
    lab/, anything outside lab/ importing lab/."""
    bad = []
    for module, deps in internal.items():
        layer = layer_of(module)
        for dep in deps:
            dep_layer = layer_of(dep)
            if dep_layer == layer or layer == LAB or dep_layer == 'pure':
                continue
            bad.append('%s (%s) imports %s (%s)' % (module, layer, dep, dep_layer))
    return bad


def deferred_imports(path):
    """(line, library) of every middleware library imported inside a function or class of a source file."""
    tree = ast.parse(open(path).read(), path)
    found = []
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            for inner in ast.walk(node):
                names = []
                if isinstance(inner, ast.Import):
                    names = [alias.name for alias in inner.names]
                elif isinstance(inner, ast.ImportFrom) and not inner.level:
                    names = [inner.module]
                found += [(inner.lineno, name.split('.')[0]) for name in names
                          if name.split('.')[0] in ROS1 + ROS2]
    return sorted(set(found))


def deferred_violations(files):
    return ['%s:%d imports %s inside a function' % (module, line, library)
            for module, path in sorted(files.items()) if layer_of(module) != LAB
            for line, library in deferred_imports(path)]


def cycles(internal):
    """Every import cycle, each as a list of modules (found by depth-first search)."""
    found, state = [], {}

    def visit(module, path):
        state[module] = 'open'
        for dep in sorted(internal.get(module, ())):
            if state.get(dep) == 'open':
                found.append(path[path.index(dep):] + [dep])
            elif dep not in state:
                visit(dep, path + [dep])
        state[module] = 'done'

    for module in sorted(internal):
        if module not in state:
            visit(module, [module])
    return found


def flat_modules(modules):
    return sorted(m for m in modules if m.count('.') == 1 and not os.path.isdir(
        os.path.join(ROOT, *m.split('.'))))


@pytest.fixture(scope='module')
def graph():
    return import_graph()


def test_the_graph_is_read(graph):
    internal, external = graph
    assert 'tutorial_controller.ros1.servo.server' in internal
    assert 'tutorial_controller.ros1.control_server' in internal['tutorial_controller.ros1.servo.server']
    assert 'rospy' in external['tutorial_controller.ros1.control_server']


def test_pure_folders_reach_no_middleware(graph):
    internal, _ = graph
    assert layer_of('tutorial_controller.servo.control') == 'pure'
    assert layer_of('tutorial_controller.ros1.servo.server') == 'ros1'
    assert pure_violations(*graph) == []


def test_each_middleware_reaches_only_its_own_libraries(graph):
    internal, external = graph
    assert 'rclpy' in external['tutorial_controller.ros2.node']
    assert 'tutorial_controller.ros2.simulator' in internal['tutorial_controller.ros2.servo.sim_node']
    assert middleware_violations(*graph) == []


def test_layers_import_downwards_only(graph):
    assert layer_violations(graph[0]) == []


def test_middleware_libraries_are_imported_at_the_top():
    assert deferred_violations(module_files()) == []


def test_no_import_cycles(graph):
    assert cycles(graph[0]) == []


def test_few_modules_are_flat(graph):
    flat = flat_modules(graph[0])
    assert len(flat) <= FLAT_MOST, flat


# --- each rule fires on a bad graph ----------------------------------------------------------------
def test_pure_rule_fires():
    internal = {'tutorial_controller.pid': {'tutorial_controller.helper'}, 'tutorial_controller.helper': set()}
    external = {'tutorial_controller.pid': set(), 'tutorial_controller.helper': {'rospy'}}
    assert sorted(pure_violations(internal, external)) == [
        'tutorial_controller.helper reaches rospy through tutorial_controller.helper',
        'tutorial_controller.pid reaches rospy through tutorial_controller.helper']


def test_pure_rule_fires_on_rclpy_too():
    internal = {'tutorial_controller.sim.clock': {'tutorial_controller.servo.new'},
                'tutorial_controller.servo.new': set()}
    external = {'tutorial_controller.sim.clock': set(), 'tutorial_controller.servo.new': {'rclpy'}}
    assert sorted(pure_violations(internal, external)) == [
        'tutorial_controller.servo.new reaches rclpy through tutorial_controller.servo.new',
        'tutorial_controller.sim.clock reaches rclpy through tutorial_controller.servo.new']


def test_middleware_rules_fire():
    internal = {'tutorial_controller.ros2.servo.sim_node': {'tutorial_controller.ros1.simulator'},
                'tutorial_controller.ros1.simulator': set(),
                'tutorial_controller.ros1.servo.sim_node': {'tutorial_controller.ros2.qos'},
                'tutorial_controller.ros2.qos': set(),
                'tutorial_controller.ros2.node': set()}
    external = {'tutorial_controller.ros2.servo.sim_node': set(), 'tutorial_controller.ros1.simulator': {'rospy'},
                'tutorial_controller.ros1.servo.sim_node': {'rospy'}, 'tutorial_controller.ros2.qos': {'rclpy'},
                'tutorial_controller.ros2.node': {'actionlib'}}
    assert sorted(middleware_violations(internal, external)) == [
        'tutorial_controller.ros1.servo.sim_node (ROS 1) reaches rclpy through tutorial_controller.ros2.qos',
        'tutorial_controller.ros2.node (ROS 2) reaches actionlib through tutorial_controller.ros2.node',
        'tutorial_controller.ros2.servo.sim_node (ROS 2) reaches rospy through tutorial_controller.ros1.simulator']


def test_layer_rules_fire():
    internal = {'tutorial_controller.servo.control': {'tutorial_controller.ros1.servo.server'},
                'tutorial_controller.ros2.node': {'tutorial_controller.ros1.node', 'tutorial_controller.air2.plant'},
                'tutorial_controller.ros1.air2.server': {'tutorial_controller.lab.demo'},
                'tutorial_controller.lab.demo': {'tutorial_controller.ros1.node'}}
    assert sorted(layer_violations(internal)) == [
        'tutorial_controller.ros1.air2.server (ros1) imports tutorial_controller.lab.demo (lab)',
        'tutorial_controller.ros2.node (ros2) imports tutorial_controller.ros1.node (ros1)',
        'tutorial_controller.servo.control (pure) imports tutorial_controller.ros1.servo.server (ros1)']


def test_deferred_import_rule_fires(tmp_path):
    pure, ros2, lab = tmp_path / 'pure.py', tmp_path / 'node.py', tmp_path / 'bench.py'
    pure.write_text('import math\n\ndef f():\n    import rospy\n')
    ros2.write_text('import rclpy\n\nclass C:\n    def f(self):\n        from rclpy.action import ActionServer\n')
    lab.write_text('def f():\n    import rclpy\n')
    files = {'tutorial_controller.servo.pure': str(pure), 'tutorial_controller.ros2.node': str(ros2),
             'tutorial_controller.lab.bench': str(lab)}
    assert deferred_violations(files) == [
        'tutorial_controller.ros2.node:5 imports rclpy inside a function',
        'tutorial_controller.servo.pure:4 imports rospy inside a function']


def test_cycle_rule_fires():
    internal = {'a': {'b'}, 'b': {'c'}, 'c': {'a'}, 'd': set()}
    assert cycles(internal) == [['a', 'b', 'c', 'a']]


def test_relative_and_function_level_imports_are_read(tmp_path):
    path = tmp_path / 'mod.py'
    path.write_text('def f():\n    from . import sibling\n    import rospy\n')
    assert imports_of(str(path), 'tutorial_controller.servo.mod', False) >= {
        'tutorial_controller.servo.sibling', 'rospy'}


def test_flat_rule_fires():
    modules = ['tutorial_controller.%s' % name for name in ('a', 'b', 'c', 'd', 'e')] + ['tutorial_controller.control']
    assert flat_modules(modules) == ['tutorial_controller.%s' % name for name in ('a', 'b', 'c', 'd', 'e')]
