"""The package's layering, read from its imports (no master, nothing imported: the sources are parsed).

Rules:
- a pure module (``PURE``: the laws, the plants, the fuzzy engine, AIR-2's maths, the simulations) imports
  neither ROS 1's client libraries (rospy, actionlib ...) nor ROS 2's (rclpy ...), nor anything that does
  (checked on the closure of its package imports);
- ROS 2 code (``ros2/`` and the robots' ``ros2_*`` modules) reaches no ROS 1 library, and no other code
  reaches a ROS 2 one;
- ``ros/`` and ``ros2/`` import no robot (``servo/``, ``air2/``) and no ``lab/``;
- nothing outside ``lab/`` imports ``lab/``;
- there is no import cycle among the package's modules;
- at most ``FLAT_MOST`` modules sit flat at the top of the package (every other one in the folder of its layer).
Each rule is also shown to fire on a deliberately bad import graph (the ``*_fires`` tests).
"""
import ast
import os

import pytest

ROOT = os.path.join(os.path.dirname(__file__), '..', '..', 'src')
PACKAGE = 'tutorial_controller'

# pure: no rospy, directly or through the package's own modules
PURE = ['tutorial_controller.pid', 'tutorial_controller.params', 'tutorial_controller.joint_state',
        'tutorial_controller.control', 'tutorial_controller.sim', 'tutorial_controller.dashboard.step_metrics',
        'tutorial_controller.dashboard.frames', 'tutorial_controller.dashboard.model',
        'tutorial_controller.dashboard.validation', 'tutorial_controller.dashboard.panels',
        'tutorial_controller.dashboard.side', 'tutorial_controller.dashboard.access',
        'tutorial_controller.fuzzy', 'tutorial_controller.servo.plant',
        'tutorial_controller.servo.control', 'tutorial_controller.air2.kinematics',
        'tutorial_controller.air2.adhesion', 'tutorial_controller.air2.plant',
        'tutorial_controller.air2.dead_reckoning', 'tutorial_controller.air2.filters',
        'tutorial_controller.air2.switcher', 'tutorial_controller.air2.sequencer',
        'tutorial_controller.air2.motion_control', 'tutorial_controller.servo.simulation',
        'tutorial_controller.air2.simulation', 'tutorial_controller.air2.messages',
        'tutorial_controller.air2.odometry', 'tutorial_controller.process', 'tutorial_controller.servo.pid_params',
        'tutorial_controller.servo.fuzzy_settings', 'tutorial_controller.air2.server_settings',
        'tutorial_controller.air2.goal_control', 'tutorial_controller.lab.step_compare',
        'tutorial_controller.lab.latency_figures', 'tutorial_controller.lab.air2_evaluation']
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


def pure_violations(internal, external):
    bad = []
    for module in internal:
        if not any(module == p or module.startswith(p + '.') for p in PURE):
            continue
        for hit, reached in reaches(internal, external, module, ROS1 + ROS2):
            bad.append('%s reaches %s through %s' % (module, hit, reached))
    return bad


def is_ros2_code(module):
    return in_layer(module, 'ros2') or module.rsplit('.', 1)[-1].startswith('ros2_')


def middleware_violations(internal, external):
    """ROS 2 code reaching a ROS 1 library, other code reaching a ROS 2 one."""
    bad = []
    for module in internal:
        ros2 = is_ros2_code(module)
        for hit, reached in reaches(internal, external, module, ROS1 if ros2 else ROS2):
            bad.append('%s (%s) reaches %s through %s' % (module, 'ROS 2' if ros2 else 'not ROS 2', hit, reached))
    return bad


def layer_violations(internal):
    bad = []
    for module, deps in internal.items():
        for dep in deps:
            for adapter in ('ros', 'ros2'):
                if in_layer(module, adapter) and any(in_layer(dep, layer) for layer in ('servo', 'air2', 'lab')):
                    bad.append('%s (%s/) imports %s' % (module, adapter, dep))
            if in_layer(dep, 'lab') and not in_layer(module, 'lab'):
                bad.append('%s imports %s (lab/ is not the runtime)' % (module, dep))
    return bad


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
    assert 'tutorial_controller.servo.server' in internal
    assert 'tutorial_controller.ros.control_server' in internal['tutorial_controller.servo.server']
    assert 'rospy' in external['tutorial_controller.ros.control_server']


def test_pure_modules_import_no_rospy(graph):
    assert pure_violations(*graph) == []


def test_ros2_code_reaches_no_rospy_and_other_code_no_rclpy(graph):
    internal, external = graph
    assert 'rclpy' in external['tutorial_controller.ros2.node']
    assert 'tutorial_controller.ros2.simulator' in internal['tutorial_controller.servo.ros2_sim']
    assert middleware_violations(*graph) == []


def test_ros_imports_no_robot_and_nothing_imports_lab(graph):
    assert layer_violations(graph[0]) == []


def test_no_import_cycles(graph):
    assert cycles(graph[0]) == []


def test_few_modules_are_flat(graph):
    flat = flat_modules(graph[0])
    assert len(flat) <= FLAT_MOST, flat


# --- each rule fires on a bad graph ----------------------------------------------------------------
def test_pure_rule_fires():
    internal = {'tutorial_controller.pid': {'tutorial_controller.helper'}, 'tutorial_controller.helper': set()}
    external = {'tutorial_controller.pid': set(), 'tutorial_controller.helper': {'rospy'}}
    assert pure_violations(internal, external) == [
        'tutorial_controller.pid reaches rospy through tutorial_controller.helper']


def test_pure_rule_fires_on_rclpy_too():
    internal = {'tutorial_controller.sim.clock': {'tutorial_controller.ros2.node'}, 'tutorial_controller.ros2.node': set()}
    external = {'tutorial_controller.sim.clock': set(), 'tutorial_controller.ros2.node': {'rclpy'}}
    assert pure_violations(internal, external) == [
        'tutorial_controller.sim.clock reaches rclpy through tutorial_controller.ros2.node']


def test_middleware_rules_fire():
    internal = {'tutorial_controller.servo.ros2_sim': {'tutorial_controller.ros.simulator'},
                'tutorial_controller.ros.simulator': set(),
                'tutorial_controller.servo.sim_node': {'tutorial_controller.ros2.qos'},
                'tutorial_controller.ros2.qos': set(),
                'tutorial_controller.ros2.node': set()}
    external = {'tutorial_controller.servo.ros2_sim': set(), 'tutorial_controller.ros.simulator': {'rospy'},
                'tutorial_controller.servo.sim_node': {'rospy'}, 'tutorial_controller.ros2.qos': {'rclpy'},
                'tutorial_controller.ros2.node': {'actionlib'}}
    assert sorted(middleware_violations(internal, external)) == [
        'tutorial_controller.ros2.node (ROS 2) reaches actionlib through tutorial_controller.ros2.node',
        'tutorial_controller.servo.ros2_sim (ROS 2) reaches rospy through tutorial_controller.ros.simulator',
        'tutorial_controller.servo.sim_node (not ROS 2) reaches rclpy through tutorial_controller.ros2.qos']


def test_layer_rules_fire():
    internal = {'tutorial_controller.ros.node': {'tutorial_controller.servo.server'},
                'tutorial_controller.ros2.node': {'tutorial_controller.air2.plant'},
                'tutorial_controller.air2.server': {'tutorial_controller.lab.demo'}}
    assert sorted(layer_violations(internal)) == [
        'tutorial_controller.air2.server imports tutorial_controller.lab.demo (lab/ is not the runtime)',
        'tutorial_controller.ros.node (ros/) imports tutorial_controller.servo.server',
        'tutorial_controller.ros2.node (ros2/) imports tutorial_controller.air2.plant']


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
