"""The servers' CPU, side by side in one run on one simulator: against the stock floor, tuned and plain.

One servo simulator at real time (1 kHz /clock, 100 Hz encoder) and, at the same time, on its clock:

- ``bare_clock``: a bare rospy node on /use_sim_time that does nothing else (rospy subscribes /clock for
  it): the floor every rospy node on simulated time pays (``python -m tutorial_controller.lab.cpu_bench``);
- ``stock``: the stock execute-callback server (``lab.stock_pid_server``), namespace /stock;
- ``pid``: TutorialServer, which drives the simulated servo; ``fuzzy``: FuzzyServer, namespace /fuzzy,
  its commands remapped away from the servo (it computes and publishes every step all the same);
- ``pid_plain``, ``fuzzy_plain``: the same two with ``~transport_tuning`` false (public rospy API only).

``tuning_features()`` runs ``pid``, ``pid_plain`` and one TutorialServer per feature of the tuning with only
that feature off (``ros1.tuning.switch.FEATURES_OFF_ENV``): what each feature buys.

Two windows of ``CPU_SECONDS``: no goal, then one goal held by each server. The figures are each process's
CPU (user + system) over the window as a percentage of a core, the control steps each server published
per simulated second (a server cheaper because it skipped steps would show here), the wall time between
each server's steps with a goal held (median, p99, largest: its loop period as this bench hears it, the
same ears for all), the simulator's achieved real-time factor, and the ratios to ``bare_clock`` measured in
the same window, against ``TARGETS``.
"""
import os
import sys
import threading
import time

from tutorial_controller.lab.processes import Running, start_launch, start_process

CPU_SECONDS = 30.0
WARM_UP_SECONDS = 5.0
TARGETS = {'pid_idle': 0.8, 'fuzzy_idle': 0.8, 'pid_active': 1.3, 'fuzzy_active': 1.4}
# the features of the tuning that act on a control server's CPU (ros1.tuning.switch.FEATURES)
SERVER_FEATURES = ('sync-publishers', 'sync-results', 'status-timer', 'status-list', 'clock-batching')


class Variant(object):
    """A server of the bench: its command, node name, action (name, kind, error topic) and environment."""

    def __init__(self, command, node, action=None, env=None):
        self.command, self.node, self.action, self.env = command, node, action, env


def _server(kind, ns, tuned=True, features_off=()):
    """TutorialServer ('pid') or FuzzyServer ('fuzzy') in namespace ``ns`` ('' drives the servo)."""
    from tutorial_controller.ros1.tuning.switch import FEATURES_OFF_ENV
    node_type, action, action_kind = {'pid': ('TutorialServer', 'pid_control', 'Tutorial'),
                                      'fuzzy': ('FuzzyServer', 'fuzzy_control', 'FuzzyControl')}[kind]
    command = ['rosrun', 'tutorial_controller', node_type, '_transport_tuning:=%s' % ('true' if tuned else 'false')]
    if kind == 'pid':
        command.append('_command_mode:=velocity')
    prefix = '/%s' % ns if ns else ''
    if ns:
        command += ['__ns:=' + ns, '/motor/servo:=%s/motor/servo' % prefix, '/control/error:=%s/control/error' % prefix]
    env = dict(os.environ, **{FEATURES_OFF_ENV: ','.join(features_off)}) if features_off else None
    return Variant(command, '%s/%s' % (prefix, node_type), ('%s/%s' % (prefix, action), action_kind,
                                                            '%s/control/error' % prefix), env)


def _floor():
    return Variant([sys.executable, '-m', 'tutorial_controller.lab.cpu_bench'], '/bare_clock')


def _stock():
    return Variant([sys.executable, '-m', 'tutorial_controller.lab.stock_pid_server', '__ns:=stock',
                    '/motor/servo:=/stock/motor/servo', '/control/error:=/stock/control/error'],
                   '/stock/TutorialServer', ('/stock/pid_control', 'Tutorial', '/stock/control/error'))


def servers():
    return {'bare_clock': _floor(), 'stock': _stock(), 'pid': _server('pid', ''), 'fuzzy': _server('fuzzy', 'fuzzy'),
            'pid_plain': _server('pid', 'pid_plain', tuned=False),
            'fuzzy_plain': _server('fuzzy', 'fuzzy_plain', tuned=False)}


def feature_servers():
    variants = {'bare_clock': _floor(), 'pid': _server('pid', ''), 'pid_plain': _server('pid', 'pid_plain', tuned=False)}
    for feature in SERVER_FEATURES:
        variants['pid_without_' + feature] = _server('pid', 'no_' + feature.replace('-', '_'), features_off=[feature])
    return variants


def _cpu(processes):
    return {name: sum(p.cpu_times()[:2]) + sum(c.cpu_times()[:2] for c in _children(p))
            for name, p in processes.items()}


def _children(process):
    try:
        return process.children(recursive=True)
    except Exception:
        return []


def _sim_now():
    import rospy
    from rosgraph_msgs.msg import Clock
    return rospy.wait_for_message('/clock', Clock, 30.0).clock.to_sec()


def _window(processes, seconds, step_counters):
    """CPU % of a core of each process, control steps per simulated s of each server, wall s, and the
    simulator's real-time factor (on a loaded machine it falls below 1: every node then sees fewer clock
    messages per wall second, the same for all)."""
    counts0 = {name: counter() for name, counter in step_counters.items()}
    sim0, cpu0, start = _sim_now(), _cpu(processes), time.perf_counter()
    time.sleep(seconds)
    cpu1, wall, sim1 = _cpu(processes), time.perf_counter() - start, _sim_now()
    cpu = {name: round(100.0 * (cpu1[name] - cpu0[name]) / wall, 2) for name in processes}
    steps = {name: round((counter() - counts0[name]) / (sim1 - sim0), 1) for name, counter in step_counters.items()}
    return cpu, steps, wall, round((sim1 - sim0) / wall, 3)


def _periods(times):
    """Median, p99 and largest wall time (ms) between a server's consecutive steps, as this bench heard
    them (its own scheduling noise is in every server's figures alike)."""
    gaps = sorted(1e3 * (b - a) for a, b in zip(times, times[1:]))
    if not gaps:
        return None
    pick = lambda q: round(gaps[min(len(gaps) - 1, int(q * len(gaps)))], 2)   # noqa: E731
    return {'median': pick(0.5), 'p99': pick(0.99), 'max': round(gaps[-1], 2), 'steps': len(times)}


def measure(variants, seconds=CPU_SECONDS):
    """CPU, steps and step periods of ``variants`` (name -> Variant) side by side: no goal, then a goal held."""
    import actionlib
    import rospy
    from actionlib_msgs.msg import GoalStatus
    from geometry_msgs.msg import Vector3
    from tutorial_controller import msg as action_msgs
    from tutorial_controller.lab.servo_bench import node_process, wait_for_node
    acting = {name: v for name, v in variants.items() if v.action}
    with Running(start_launch('servo_sim.launch', command_mode='velocity', real_time_factor='1')):
        wait_for_node('/servo_sim')   # it sets /use_sim_time, which the nodes below read at start
        with Running(*[start_process(v.command, env=v.env) for v in variants.values()]):
            for v in variants.values():
                wait_for_node(v.node)
            processes = {name: node_process(v.node) for name, v in variants.items()}
            counts = {name: [0] for name in acting}
            arrivals = {name: [] for name in acting}   # wall s of each step's error message, goal held
            recording = threading.Event()

            def counter(name):
                def on_error(_msg):
                    counts[name][0] += 1
                    if recording.is_set():
                        arrivals[name].append(time.monotonic())
                return on_error
            subs = [rospy.Subscriber(v.action[2], Vector3, counter(name), queue_size=100)
                    for name, v in acting.items()]
            step_counters = {name: (lambda name=name: counts[name][0]) for name in acting}
            clients = {}
            for name, v in acting.items():
                action, kind, _ = v.action
                client = actionlib.SimpleActionClient(action, getattr(action_msgs, kind + 'Action'))
                if not client.wait_for_server(rospy.Duration(60.0)):
                    raise RuntimeError('no action server %s' % action)
                clients[name] = (client, getattr(action_msgs, kind + 'Goal'))
            time.sleep(WARM_UP_SECONDS)
            idle_cpu, idle_steps, idle_wall, idle_rtf = _window(processes, seconds, step_counters)
            for client, goal_class in clients.values():
                client.send_goal(goal_class(position=0.5))
            time.sleep(WARM_UP_SECONDS)
            recording.set()
            active_cpu, active_steps, active_wall, active_rtf = _window(processes, seconds, step_counters)
            recording.clear()
            states = {name: client.get_state() for name, (client, _) in clients.items()}
            for client, _ in clients.values():
                client.cancel_all_goals()
            for sub in subs:
                sub.unregister()
    floor = {'idle': idle_cpu['bare_clock'], 'active': active_cpu['bare_clock']}
    ratios = {}
    for name in acting:
        ratios[name + '_idle'] = round(idle_cpu[name] / floor['idle'], 3)
        ratios[name + '_active'] = round(active_cpu[name] / floor['active'], 3)
    return {'window_seconds': round(min(idle_wall, active_wall), 1),
            'sim_real_time_factor': {'no_goal': idle_rtf, 'goal_held': active_rtf},
            'cpu_percent_no_goal': idle_cpu, 'cpu_percent_goal_held': active_cpu,
            'control_steps_per_sim_s_no_goal': idle_steps, 'control_steps_per_sim_s_goal_held': active_steps,
            'step_period_ms_goal_held': {name: _periods(times) for name, times in arrivals.items()},
            'goals_still_active_at_end': {name: state == GoalStatus.ACTIVE for name, state in states.items()},
            'ratio_to_bare_clock': ratios}


def run(seconds=CPU_SECONDS):
    figures = measure(servers(), seconds)
    ratios = figures['ratio_to_bare_clock']
    figures.update(targets=TARGETS, targets_met=all(ratios[k] <= v for k, v in TARGETS.items()))
    return figures


def tuning_features(seconds=CPU_SECONDS):
    figures = measure(feature_servers(), seconds)
    for window in ('cpu_percent_no_goal', 'cpu_percent_goal_held'):
        cpu = figures[window]
        figures[window.replace('cpu_percent', 'saved_percent_of_a_core')] = {
            name[len('pid_without_'):]: round(cpu[name] - cpu['pid'], 2) for name in cpu if name.startswith('pid_without_')}
    return figures


def bare_clock_node():
    """The stock floor: a rospy node on /use_sim_time that only receives /clock."""
    import rospy
    rospy.init_node('bare_clock')
    rospy.spin()


if __name__ == '__main__':
    bare_clock_node()
