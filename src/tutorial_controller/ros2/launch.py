"""One command per scenario on ROS 2, in place of ``roslaunch`` (``ros2 launch`` has no wheel on PyPI): the
same node set as ``launch/tutorial.launch``, ``fuzzycontrol.launch`` and ``air2.launch``, with their
arguments, defaults and docs read from those files (``launch_args``: every ``<arg>`` but the ROS-1-only
ones, ``ROS1_ONLY``; the command mode a file gives the simulator it includes, ``included_values``), each node
a process of the ROS 2 venv's python; SIGINT
(Ctrl-C) or SIGTERM stops them all (SIGINT to each, the last started first; SIGKILL to one still running
after ``STOP_S``)::

    tools/ros2_env.sh python -m tutorial_controller.ros2.launch tutorial real_time_factor:=5
    tools/ros2_env.sh python -m tutorial_controller.ros2.launch fuzzycontrol
    tools/ros2_env.sh python -m tutorial_controller.ros2.launch air2 real_time_factor:=4 client:=false
    tools/ros2_env.sh python -m tutorial_controller.ros2.launch tutorial --help    # its arguments

Every node reads the scenario's params file, ``config/ros2/<scenario>.yaml`` (``ros__parameters`` layout;
the ROS 1 launch file's configuration, with its arguments' defaults: ``scenario_params``, and
test_launch_files keeps the two equal), then ``params_file:=FILE`` if given (so that it need hold only what
it changes; checked before any node starts: one line naming the file, exit 2), then the arguments given on
the command line as ``-p`` (the last word).

``output:=screen`` (the default) leaves the nodes' output on this terminal; ``output:=log`` writes each to
``$ROS_LOG_DIR/launch/<node>-<time>.log`` (``~/.ros/log`` by default). The launch files' arguments that need
a package with no wheel on PyPI (``rviz``) or rospy (``transport_tuning``, the respawns) are refused
with a line saying so. The AIR-2 nodes get config/air2.yaml and
config/air2_control.yaml as parameters, as the launch files load them. The launcher exits when every node
has ended, with the first non-zero exit status of a node (0 after a stop).

``record:=true`` records the launch file's ``rosbag record`` topics by their ROS 2 names
(``record.topics``) with the node ``recorder`` (``ros2.recorder``) into the rosbag2 folder ``bag:=`` (MCAP
storage; a ``.bag`` ending of the ROS 1 default is dropped: ``~/.ros/tutorial_pid``); an existing folder is
refused before anything starts, as ``ros2 bag record`` refuses it. ``foxglove:=true`` adds the Foxglove
WebSocket server (``ros2.foxglove_bridge``) on ``foxglove_bind:=``/``foxglove_port:=``
(127.0.0.1:8765; wider only with ``allow_remote:=true``). ``dashboard:=true`` adds the browser dashboard
(``ros2.dashboard.node``) on ``bind:=``/``port:=`` (127.0.0.1:8080; wider needs the token, ``token:=``).
"""
import collections
import os
import re
import signal
import subprocess
import sys
import threading
import time

import yaml
from xml.etree import ElementTree

from tutorial_controller.record.topics import ros2_topics
from tutorial_controller.resources import package_file
from tutorial_controller.ros2 import params_file


STOP_S = 5.0   # wall s a node has to end after SIGINT
Node = collections.namedtuple('Node', 'name module args params namespace remaps params_files')
Node.__new__.__defaults__ = ({}, ())
PARAMS_FILE_ARG = ('', "a params file (ros__parameters layout) read after the scenario's own, "
                       "config/ros2/<scenario>.yaml")
# arguments of the ROS 1 launch files that need what ROS 2 on PyPI does not have
ROS1_ONLY = {'rviz': 'RViz has no wheel on PyPI', 'transport_tuning': 'the tuning is rospy\'s',
             'server_respawn': 'no respawn on ROS 2 here', 'sim_respawn': 'no respawn on ROS 2 here'}

PACKAGE_DIR = re.compile(r'\$\(find tutorial_controller\)')
ENV = re.compile(r'\$\(env (\w+)\)')


def _substituted(text):
    """A launch file's value with ``$(find tutorial_controller)`` and ``$(env NAME)`` resolved (as roslaunch
    does; an unset variable gives ''); any other substitution is a LaunchError."""
    text = ENV.sub(lambda match: os.environ.get(match.group(1), ''), PACKAGE_DIR.sub(package_file(), text))
    if '$(' in text:
        raise LaunchError('a launch file substitution the ROS 2 launcher does not resolve: %r' % text)
    return text


def launch_args(name):
    """The arguments of ``launch/<name>`` that mean something on ROS 2 (not in ``ROS1_ONLY``), in the file's
    order: name -> (default, doc), as the file says them."""
    root = ElementTree.parse(package_file('launch', name)).getroot()
    return collections.OrderedDict((arg.get('name'), (_substituted(arg.get('default')), arg.get('doc', '')))
                                   for arg in root.findall('arg')
                                   if arg.get('default') is not None and arg.get('name') not in ROS1_ONLY)


def included_values(name):
    """The fixed values (no substitution) that ``launch/<name>`` gives the files it includes: arg -> value."""
    root = ElementTree.parse(package_file('launch', name)).getroot()
    return {arg.get('name'): arg.get('value') for include in root.iter('include') for arg in include.findall('arg')
            if '$(' not in arg.get('value', '$(')}


def _servo(kind, launch_file, a):
    command_mode = included_values(launch_file)['command_mode']
    sim = {'command_mode': command_mode, 'use_sim_time': a['use_sim_time'], 'gui': a['gui'],
           'real_time_factor': a['real_time_factor'], 'clock_rate': a['clock_rate'],
           'command_timeout': a['command_timeout'], 'realtime_priority': a['sim_realtime_priority']}
    server = {'use_sim_time': a['use_sim_time'], 'command_mode': command_mode, 'rate': a['rate'],
              'goal_tolerance': a['goal_tolerance'], 'sensor_timeout': a['sensor_timeout'],
              'realtime_priority': a['realtime_priority']}
    if kind == 'fuzzy':
        server.update(definition=os.path.abspath(a['definition']) if a['definition'] else '',
                      out_of_range=a['out_of_range'])
    name = {'pid': 'Tutorial', 'fuzzy': 'Fuzzy'}[kind]
    nodes = _recorder(launch_file, a) + [Node('servo_sim', 'tutorial_controller.ros2.servo.sim_node', [], sim, None),
             Node(name + 'Server', 'tutorial_controller.ros2.servo.server', [kind], server, None)]
    if a['client'] == 'true':
        nodes.append(Node(name + 'Client', 'tutorial_controller.ros2.servo.client', [kind], {}, None))
    return nodes + _foxglove(kind, a, None) + _dashboard(kind, a, None)


def bag_folder(value):
    """The rosbag2 folder of a ``bag:=`` value (a ROS 1 bag's ``.bag`` ending dropped), absolute; LaunchError
    when it is there already."""
    folder = os.path.abspath(os.path.expanduser(value[:-len('.bag')] if value.endswith('.bag') else value))
    if os.path.exists(folder):
        raise LaunchError('bag %s exists: remove it or give another bag:=' % folder)
    return folder


def _recorder(launch_file, a):
    """The recorder node first (so that it hears the others from their start) when ``record:=true``."""
    record, bag = a['record'] == 'true', a['bag']
    if not record:
        return []
    params = {'bag': bag_folder(bag), 'topics': ' '.join(ros2_topics(launch_file)),
              'use_sim_time': a['use_sim_time']}
    return [Node('recorder', 'tutorial_controller.ros2.recorder', [], params, None)]


def _foxglove(controller, a, namespace):
    """The Foxglove bridge (``ros2.foxglove_bridge``) when ``foxglove:=true``."""
    params = {'controller': controller, 'port': a['foxglove_port'], 'bind': a['foxglove_bind'],
              'allow_remote': a['allow_remote'], 'use_sim_time': a['use_sim_time']}
    if a['foxglove'] != 'true':
        return []
    return [Node('foxglove_bridge', 'tutorial_controller.ros2.foxglove_bridge', [], params, namespace)]


def _dashboard(controller, a, namespace):
    """The browser dashboard (``ros2.dashboard.node``) when ``dashboard:=true``."""
    params = {'controller': controller, 'port': a['port'], 'bind': a['bind'], 'token': a['token'],
              'use_sim_time': a['use_sim_time']}
    if a['dashboard'] != 'true':
        return []
    return [Node('dashboard', 'tutorial_controller.ros2.dashboard.node', [], params, namespace)]


def _flat_yaml(*names, mappings=False):
    """The scalar and list entries of config files (a mapping, such as the AIR-2 gains, only with
    ``mappings``: a ROS 2 params file nests it, ``-p`` cannot)."""

    values = {}
    for name in names:
        with open(package_file('config', name)) as stream:
            values.update({k: v for k, v in yaml.safe_load(stream).items() if mappings or not isinstance(v, dict)})
    return values


def _air2(a, mappings=False):
    ns = '/' + a['ns'].strip('/')
    physical = _flat_yaml('air2.yaml')
    sim = dict(physical, use_sim_time=a['use_sim_time'], gui=a['gui'], real_time_factor=a['real_time_factor'],
               imu_gyro_noise=a['imu_gyro_noise'], seed=a['seed'], command_timeout=a['command_timeout'],
               realtime_priority=a['sim_realtime_priority'])
    server = dict(_flat_yaml('air2.yaml', 'air2_control.yaml', mappings=mappings), use_sim_time=a['use_sim_time'],
                  goal_tolerance=a['goal_tolerance'], sensor_timeout=a['sensor_timeout'],
                  realtime_priority=a['realtime_priority'])
    nodes = [Node('air2_sim', 'tutorial_controller.ros2.air2.sim_node', [], sim, ns),
             Node('air2_odometry', 'tutorial_controller.ros2.air2.odometry_node', [], physical, ns),
             Node('air2_server', 'tutorial_controller.ros2.air2.server', [], server, ns, {'imu': a['imu_topic']})]
    if a['client'] == 'true':
        nodes.append(Node('air2_client', 'tutorial_controller.ros2.air2.client', [], {}, ns))
    return nodes + _foxglove('air2', a, ns) + _dashboard('air2', a, ns)


class LaunchError(ValueError):
    pass


SCENARIOS = {   # name -> (what it starts, its arguments from its launch file, the node set from their values)
    'tutorial': ('the chapter\'s PID experiment (launch/tutorial.launch): servo_sim on velocity commands, '
                 'TutorialServer, TutorialClient', launch_args('tutorial.launch'),
                 lambda a: _servo('pid', 'tutorial.launch', a)),
    'fuzzycontrol': ('the chapter\'s fuzzy experiment (launch/fuzzycontrol.launch): servo_sim on position '
                     'commands, FuzzyServer, FuzzyClient', launch_args('fuzzycontrol.launch'),
                     lambda a: _servo('fuzzy', 'fuzzycontrol.launch', a)),
    'air2': ('AIR-2 (launch/air2.launch): air2_sim, air2_odometry, air2_server, air2_client in the robot\'s '
             'namespace', launch_args('air2.launch'), _air2),
}


def _value(value):
    """A parameter as ``-p name:=value`` takes it (YAML)."""
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, (list, tuple)):
        return '[%s]' % ', '.join(_value(v) for v in value)
    if value == '':
        return "''"     # rcl refuses an empty override; YAML's empty string
    return str(value)


def _typed(value):
    """A launch file's text value as the YAML value ``-p`` would make of it."""
    return yaml.safe_load(_value(value)) if isinstance(value, str) else value


# a launch file's value that is the node's own default, written so in a params file ('' = the package's
# config/fuzzy/servo.yaml: a path would be this machine's)
NODE_DEFAULTS = {('FuzzyServer', 'definition'): ('', ('config', 'fuzzy', 'servo.yaml'))}


def _as_shipped(node, name, value):
    default, path = NODE_DEFAULTS.get((node, name), (None, None))
    return default if path and value == package_file(*path) else _typed(value)


def scenario_params(scenario):
    """The scenario's configuration as a params file's document: ``/**/<node>`` -> ``ros__parameters`` ->
    the parameters the ROS 1 launch file gives the node, with its arguments' defaults (``/**``: in any
    namespace, so that AIR-2's ``ns:=`` keeps it)."""
    _, spec, build = SCENARIOS[scenario]
    defaults = {name: default for name, (default, _) in spec.items()}
    nodes = _air2(defaults, mappings=True) if scenario == 'air2' else build(defaults)
    return {'/**/%s' % node.name: {'ros__parameters': {k: _as_shipped(node.name, k, v)
                                                       for k, v in sorted(node.params.items())}}
            for node in nodes if node.params}


def params_file_of(scenario):
    return package_file('config', 'ros2', '%s.yaml' % scenario)


def with_params_files(scenario, values):
    """The scenario's nodes for ``values``: each reads the scenario's params file and ``params_file:=``'s,
    and takes as ``-p`` only what differs from the defaults (the files hold those)."""
    _, spec, build = SCENARIOS[scenario]
    defaults = {name: default for name, (default, _) in spec.items()}
    files = (params_file_of(scenario),) + ((os.path.abspath(values['params_file']),) if values['params_file'] else ())
    by_default = {node.name: node.params for node in build(defaults)}
    return [node._replace(params={k: v for k, v in node.params.items() if by_default.get(node.name, {}).get(k) != v},
                          params_files=files) for node in build(values)]


def arguments(scenario, words):
    """The scenario's arguments from ``name:=value`` words over its defaults; LaunchError on nonsense."""
    _, spec, _ = SCENARIOS[scenario]
    spec = dict(spec, params_file=PARAMS_FILE_ARG)
    values = {name: default for name, (default, _) in spec.items()}
    for word in words:
        name, sep, value = word.partition(':=')
        if not sep:
            raise LaunchError('expected name:=value, got %r' % word)
        if name in ROS1_ONLY and name not in spec:
            raise LaunchError('argument %s is not on ROS 2: %s' % (name, ROS1_ONLY[name]))
        if name not in spec:
            raise LaunchError('%s has no argument %s (it has: %s)' % (scenario, name, ', '.join(spec)))
        values[name] = value
    if values.get('output') not in ('screen', 'log'):
        raise LaunchError('output must be screen or log, not %r' % values.get('output'))
    if values['params_file']:
        try:
            params_file.load(values['params_file'])
        except params_file.ParamsFileError as error:
            raise LaunchError(str(error))
    return values


def command(node):
    """The node's command line: the venv's python, its module, its remaps and parameters."""
    args = [sys.executable, '-m', node.module] + list(node.args) + ['--ros-args', '-r', '__node:=' + node.name]
    for name, to in sorted(node.remaps.items()):
        if name != to:
            args += ['-r', '%s:=%s' % (name, to)]
    if node.namespace:
        args += ['-r', '__ns:=' + node.namespace]
    for path in node.params_files:
        args += ['--params-file', path]
    for name, value in sorted(node.params.items()):
        args += ['-p', '%s:=%s' % (name, _value(value))]
    return args


class Launch(object):
    """The processes of one scenario; ``stop()`` ends them (see the module docstring)."""

    def __init__(self, nodes, output='screen', log_dir=None):
        self.processes = []
        self.log_paths = {}
        for node in nodes:
            stream = None
            if output == 'log':
                log_dir = log_dir or os.path.join(os.environ.get('ROS_LOG_DIR') or os.path.expanduser('~/.ros/log'),
                                                  'launch')
                os.makedirs(log_dir, exist_ok=True)
                path = os.path.join(log_dir, '%s-%d.log' % (node.name, time.time_ns()))
                self.log_paths[node.name] = path
                stream = open(path, 'w')
            process = subprocess.Popen(command(node), stdout=stream, stderr=subprocess.STDOUT if stream else None)
            if stream:
                stream.close()
            self.processes.append((node.name, process))

    def running(self):
        return [name for name, process in self.processes if process.poll() is None]

    def stop(self, timeout=STOP_S):
        for _, process in reversed(self.processes):
            if process.poll() is None:
                process.send_signal(signal.SIGINT)
        deadline = time.monotonic() + timeout
        for name, process in self.processes:
            try:
                process.wait(max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                print('launch: %s did not end within %g s of SIGINT: killed' % (name, timeout), file=sys.stderr)
                process.kill()
                process.wait()

    def status(self):
        """The first non-zero exit status of a node, else 0."""
        return next((process.returncode for _, process in self.processes if process.returncode), 0)


def usage(scenario=None):
    if scenario is None:
        lines = ['usage: python -m tutorial_controller.ros2.launch SCENARIO [name:=value ...] (--help: its arguments)']
        lines += ['  %-13s %s' % (name, doc) for name, (doc, _, _) in sorted(SCENARIOS.items())]
        return '\n'.join(lines)
    doc, spec, _ = SCENARIOS[scenario]
    spec = dict(spec, params_file=PARAMS_FILE_ARG)
    return '\n'.join(['%s: %s' % (scenario, doc)] + ['  %s:=%s  %s' % (name, default, text)
                                                      for name, (default, text) in spec.items()])


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] not in SCENARIOS:
        print(usage(), file=sys.stderr)
        return 2
    scenario, words = argv[0], argv[1:]
    if '--help' in words or '-h' in words:
        print(usage(scenario))
        return 0
    try:
        values = arguments(scenario, words)
        nodes = with_params_files(scenario, values)
    except LaunchError as error:
        print('launch: %s' % error, file=sys.stderr)
        return 2
    stop = threading.Event()
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, lambda *_: stop.set())
    launch = Launch(nodes, values['output'])
    print('launch: %s: %s' % (scenario, ', '.join('%s (pid %d)' % (name, p.pid) for name, p in launch.processes)),
          file=sys.stderr)
    while not stop.wait(0.2) and launch.running():
        pass
    launch.stop()
    for name, process in launch.processes:
        if process.returncode:
            print('launch: %s ended with status %d' % (name, process.returncode), file=sys.stderr)
    return launch.status()


if __name__ == '__main__':
    sys.exit(main())
