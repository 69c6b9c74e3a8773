"""The CPU bench of issue 13: each server's CPU against the stock floor, measured side by side in one run.

One servo simulator at real time (1 kHz /clock, 100 Hz encoder) and, at the same time, on its clock:

- ``bare_clock``: a bare rospy node on /use_sim_time that does nothing else (rospy subscribes /clock for
  it): the floor every rospy node on simulated time pays (``python -m tutorial_controller.lab.cpu_bench``);
- ``stock``: the stock execute-callback server (``lab.stock_pid_server``), namespace /stock;
- ``pid``: TutorialServer, which drives the simulated servo; ``fuzzy``: FuzzyServer, namespace /fuzzy,
  its commands remapped away from the servo (it computes and publishes every step all the same).

Two windows of ``CPU_SECONDS``: no goal, then one goal held by each server. The figures are each process's
CPU (user + system) over the window as a percentage of a core, the control steps each server published
per simulated second (a server cheaper because it skipped steps would show here), the wall time between
each server's steps with a goal held (median, p99, largest: its loop period as this bench hears it, the
same ears for all three), the simulator's achieved real-time factor, and the ratios to ``bare_clock``
measured in the same window, against the targets of issue 13.
"""
import sys
import threading
import time

from tutorial_controller.lab.processes import Running, start_launch, start_process

CPU_SECONDS = 30.0
WARM_UP_SECONDS = 5.0
TARGETS = {'pid_idle': 0.8, 'fuzzy_idle': 0.8, 'pid_active': 1.3, 'fuzzy_active': 1.4}


def _servers():
    python = sys.executable
    return {
        'bare_clock': [python, '-m', 'tutorial_controller.lab.cpu_bench'],
        'stock': [python, '-m', 'tutorial_controller.lab.stock_pid_server', '__ns:=stock',
                  '/motor/servo:=/stock/motor/servo', '/control/error:=/stock/control/error'],
        'pid': ['rosrun', 'tutorial_controller', 'TutorialServer', '_command_mode:=velocity'],
        'fuzzy': ['rosrun', 'tutorial_controller', 'FuzzyServer', '__ns:=fuzzy',
                  '/motor/servo:=/fuzzy/motor/servo', '/control/error:=/fuzzy/control/error'],
    }


NODES = {'bare_clock': '/bare_clock', 'stock': '/stock/TutorialServer', 'pid': '/TutorialServer',
         'fuzzy': '/fuzzy/FuzzyServer'}
ACTIONS = {'stock': ('/stock/pid_control', 'Tutorial', '/stock/control/error'),
           'pid': ('/pid_control', 'Tutorial', '/control/error'),
           'fuzzy': ('/fuzzy/fuzzy_control', 'FuzzyControl', '/fuzzy/control/error')}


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


def run(seconds=CPU_SECONDS):
    import actionlib
    import rospy
    from geometry_msgs.msg import Vector3
    from tutorial_controller import msg as action_msgs
    from tutorial_controller.lab.servo_bench import node_process, wait_for_node
    with Running(start_launch('servo_sim.launch', command_mode='velocity', real_time_factor='1')):
        wait_for_node('/servo_sim')   # it sets /use_sim_time, which the nodes below read at start
        with Running(*[start_process(command) for command in _servers().values()]):
            for node in NODES.values():
                wait_for_node(node)
            processes = {name: node_process(node) for name, node in NODES.items()}
            counts = {name: [0] for name in ACTIONS}
            arrivals = {name: [] for name in ACTIONS}   # wall s of each step's error message, goal held
            recording = threading.Event()

            def counter(name):
                def on_error(_msg):
                    counts[name][0] += 1
                    if recording.is_set():
                        arrivals[name].append(time.monotonic())
                return on_error
            subs = [rospy.Subscriber(topic, Vector3, counter(name), queue_size=100)
                    for name, (_, _, topic) in ACTIONS.items()]
            step_counters = {name: (lambda name=name: counts[name][0]) for name in ACTIONS}
            clients = {}
            for name, (action, kind, _) in ACTIONS.items():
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
    from actionlib_msgs.msg import GoalStatus
    floor_idle, floor_active = idle_cpu['bare_clock'], active_cpu['bare_clock']
    ratios = {'pid_idle': idle_cpu['pid'] / floor_idle, 'fuzzy_idle': idle_cpu['fuzzy'] / floor_idle,
              'stock_idle': idle_cpu['stock'] / floor_idle,
              'pid_active': active_cpu['pid'] / floor_active, 'fuzzy_active': active_cpu['fuzzy'] / floor_active,
              'stock_active': active_cpu['stock'] / floor_active}
    return {'window_seconds': round(min(idle_wall, active_wall), 1),
            'sim_real_time_factor': {'no_goal': idle_rtf, 'goal_held': active_rtf},
            'cpu_percent_no_goal': idle_cpu, 'cpu_percent_goal_held': active_cpu,
            'control_steps_per_sim_s_no_goal': idle_steps, 'control_steps_per_sim_s_goal_held': active_steps,
            'step_period_ms_goal_held': {name: _periods(times) for name, times in arrivals.items()},
            'goals_still_active_at_end': {name: state == GoalStatus.ACTIVE for name, state in states.items()},
            'ratio_to_bare_clock': {k: round(v, 3) for k, v in ratios.items()},
            'targets': TARGETS, 'targets_met': all(ratios[k] <= v for k, v in TARGETS.items())}


def bare_clock_node():
    """The stock floor: a rospy node on /use_sim_time that only receives /clock."""
    import rospy
    rospy.init_node('bare_clock')
    rospy.spin()


if __name__ == '__main__':
    bare_clock_node()
