"""One command per scenario on ROS 2, in place of ``roslaunch`` (``ros2 launch`` has no wheel on PyPI): the
same node set as ``launch/tutorial.launch``, ``fuzzycontrol.launch`` and ``air2.launch``, with the same
arguments (those that mean something on ROS 2), each node a process of the ROS 2 venv's python; SIGINT
(Ctrl-C) or SIGTERM stops them all (SIGINT to each, the last started first; SIGKILL to one still running
after ``STOP_S``)::

    tools/ros2_env.sh python -m tutorial_controller.ros2.launch tutorial real_time_factor:=5
    tools/ros2_env.sh python -m tutorial_controller.ros2.launch fuzzycontrol
    tools/ros2_env.sh python -m tutorial_controller.ros2.launch air2 real_time_factor:=4 client:=false
    tools/ros2_env.sh python -m tutorial_controller.ros2.launch tutorial --help    # its arguments

``output:=screen`` (the default) leaves the nodes' output on this terminal; ``output:=log`` writes each to
``$ROS_LOG_DIR/launch/<node>-<time>.log`` (``~/.ros/log`` by default). The launch files' arguments that need
a package with no wheel on PyPI (``rviz``, ``record``, ``dashboard``) or rospy (``transport_tuning``, the
respawns) are refused with a line saying so. The AIR-2 nodes get config/air2.yaml and
config/air2_control.yaml as parameters, as the launch files load them. The launcher exits when every node
has ended, with the first non-zero exit status of a node (0 after a stop).
"""
import collections
import os
import signal
import subprocess
import sys
import threading
import time

import yaml

from tutorial_controller.resources import package_file


STOP_S = 5.0   # wall s a node has to end after SIGINT
Node = collections.namedtuple('Node', 'name module args params namespace remaps')
Node.__new__.__defaults__ = ({},)
# arguments of the ROS 1 launch files that need what ROS 2 on PyPI does not have
ROS1_ONLY = {'rviz': 'RViz has no wheel on PyPI', 'record': 'rosbag has no wheel on PyPI',
             'bag': 'rosbag has no wheel on PyPI', 'dashboard': 'the dashboard is a rospy node',
             'port': 'the dashboard is a rospy node', 'bind': 'the dashboard is a rospy node',
             'token': 'the dashboard is a rospy node', 'transport_tuning': 'the tuning is rospy\'s',
             'server_respawn': 'no respawn on ROS 2 here', 'sim_respawn': 'no respawn on ROS 2 here'}

SERVO_ARGS = collections.OrderedDict([
    ('use_sim_time', ('true', "run on the simulator's /clock")),
    ('gui', ('false', 'open the PyBullet GUI')),
    ('real_time_factor', ('1.0', 'simulated s per wall s; 0: as fast as possible')),
    ('clock_rate', ('1000.0', '/clock messages per simulated s')),
    ('rate', ('100.0', 'control rate of the server, Hz')),
    ('goal_tolerance', ('0.0', 'rad; > 0: goals succeed once settled (0: run until preempted)')),
    ('sensor_timeout', ('0.5', 's of encoder silence (sim time) that aborts a goal')),
    ('realtime_priority', ('0', "1-99: the server's threads on SCHED_RR at that priority")),
    ('command_timeout', ('0.2', 's of sim time: the simulator replaces an older command by the safe one')),
    ('sim_realtime_priority', ('0', "1-99: the simulator's threads on SCHED_RR at that priority")),
    ('client', ('true', 'start the client (/cmd_pos -> goals)')),
    ('output', ('screen', "the nodes' output: screen or log")),
])
FUZZY_ARGS = collections.OrderedDict(list(SERVO_ARGS.items()) + [
    ('definition', ('', 'fuzzy definition: YAML, or an .fll file saved by QtFuzzyLite (empty: the package\'s)')),
    ('out_of_range', ('zero', 'zero (fuzzylite, the original) or clamp (scikit-fuzzy)')),
])
AIR2_ARGS = collections.OrderedDict([
    ('ns', ('air2', "the robot's namespace")),
    ('use_sim_time', ('true', "run on the simulator's /clock")),
    ('gui', ('false', 'open the PyBullet GUI')),
    ('real_time_factor', ('1.0', 'simulated s per wall s (with the controllers in the loop: a paced factor)')),
    ('imu_gyro_noise', ('0.02', 'std dev of the gyro noise, rad/s')),
    ('seed', ('0', 'seed of the IMU noise')),
    ('client', ('true', 'start the cmd_vel client')),
    ('goal_tolerance', ('0.0', 'fraction of the set-point; > 0: goals succeed once settled')),
    ('sensor_timeout', ('0.5', 's of sensor silence that aborts a goal (sim time)')),
    ('realtime_priority', ('0', "1-99: the server's threads on SCHED_RR at that priority")),
    ('imu_topic', ('imu', 'the IMU topic the server listens to')),
    ('output', ('screen', "the nodes' output: screen or log")),
    ('sim_realtime_priority', ('0', "1-99: the simulator's threads on SCHED_RR at that priority")),
    ('command_timeout', ('1.0', 's of sim time: the simulator stops and holds a wheel whose command is older')),
])


def _servo(kind, command_mode, a):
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
    nodes = [Node('servo_sim', 'tutorial_controller.ros2.servo.sim_node', [], sim, None),
             Node(name + 'Server', 'tutorial_controller.ros2.servo.server', [kind], server, None)]
    if a['client'] == 'true':
        nodes.append(Node(name + 'Client', 'tutorial_controller.ros2.servo.client', [kind], {}, None))
    return nodes


def _flat_yaml(*names):
    """The scalar and list entries of config files (a mapping, such as the AIR-2 gains, stays the node's
    default, which is the same file's)."""

    values = {}
    for name in names:
        with open(package_file('config', name)) as stream:
            values.update({k: v for k, v in yaml.safe_load(stream).items() if not isinstance(v, dict)})
    return values


def _air2(a):
    ns = '/' + a['ns'].strip('/')
    physical = _flat_yaml('air2.yaml')
    sim = dict(physical, use_sim_time=a['use_sim_time'], gui=a['gui'], real_time_factor=a['real_time_factor'],
               imu_gyro_noise=a['imu_gyro_noise'], seed=a['seed'], command_timeout=a['command_timeout'],
               realtime_priority=a['sim_realtime_priority'])
    server = dict(_flat_yaml('air2.yaml', 'air2_control.yaml'), use_sim_time=a['use_sim_time'],
                  goal_tolerance=a['goal_tolerance'], sensor_timeout=a['sensor_timeout'],
                  realtime_priority=a['realtime_priority'])
    nodes = [Node('air2_sim', 'tutorial_controller.ros2.air2.sim_node', [], sim, ns),
             Node('air2_odometry', 'tutorial_controller.ros2.air2.odometry_node', [], physical, ns),
             Node('air2_server', 'tutorial_controller.ros2.air2.server', [], server, ns, {'imu': a['imu_topic']})]
    if a['client'] == 'true':
        nodes.append(Node('air2_client', 'tutorial_controller.ros2.air2.client', [], {}, ns))
    return nodes


SCENARIOS = {
    'tutorial': ('the chapter\'s PID experiment (launch/tutorial.launch): servo_sim on velocity commands, '
                 'TutorialServer, TutorialClient', SERVO_ARGS, lambda a: _servo('pid', 'velocity', a)),
    'fuzzycontrol': ('the chapter\'s fuzzy experiment (launch/fuzzycontrol.launch): servo_sim on position '
                     'commands, FuzzyServer, FuzzyClient', FUZZY_ARGS, lambda a: _servo('fuzzy', 'position', a)),
    'air2': ('AIR-2 (launch/air2.launch): air2_sim, air2_odometry, air2_server, air2_client in the robot\'s '
             'namespace', AIR2_ARGS, _air2),
}


class LaunchError(ValueError):
    pass


def _value(value):
    """A parameter as ``-p name:=value`` takes it (YAML)."""
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, (list, tuple)):
        return '[%s]' % ', '.join(_value(v) for v in value)
    if value == '':
        return "''"     # rcl refuses an empty override; YAML's empty string
    return str(value)


def arguments(scenario, words):
    """The scenario's arguments from ``name:=value`` words over its defaults; LaunchError on nonsense."""
    _, spec, _ = SCENARIOS[scenario]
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
    return values


def command(node):
    """The node's command line: the venv's python, its module, its remaps and parameters."""
    args = [sys.executable, '-m', node.module] + list(node.args) + ['--ros-args', '-r', '__node:=' + node.name]
    for name, to in sorted(node.remaps.items()):
        if name != to:
            args += ['-r', '%s:=%s' % (name, to)]
    if node.namespace:
        args += ['-r', '__ns:=' + node.namespace]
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
    except LaunchError as error:
        print('launch: %s' % error, file=sys.stderr)
        return 2
    stop = threading.Event()
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, lambda *_: stop.set())
    launch = Launch(SCENARIOS[scenario][2](values), values['output'])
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
