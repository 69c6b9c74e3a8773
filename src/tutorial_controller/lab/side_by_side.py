"""Launches side by side: tutorial.launch of one or more checkouts, or with other arguments, all at the same
time, each on a ROS master of its own, a goal held in each, and every node's CPU over the same windows.

    tools/env.sh python -m tutorial_controller.lab.side_by_side [--windows N] [--window S] \\
        NAME=[CHECKOUT][:ARG:=VALUE ...] ...

A CHECKOUT (default: this one) must be built; another commit is one worktree away (``git worktree add
--detach /tmp/old COMMIT``, then ``VENV=... bash /tmp/old/tools/build.sh``). Each launch is headless on sim
time with its nodes' output to log files, at real-time factor 1 unless its arguments say otherwise. JSON on
stdout: per launch and node the CPU % of a core in each window; for servo_sim also the CPU ms per simulated
second (simulated time counted from the /clock messages it published, read from its getBusStats) and the
real-time factor it achieved; and per window each simulator's CPU per simulated second as a ratio to the
first launch's, the comparison that holds on a loaded machine.
"""
import json
import os
import subprocess
import sys
import time
import xmlrpc.client

from tutorial_controller.lab.processes import free_port, stop_process, wait_until
from tutorial_controller.sim.clock import Schedule

WINDOWS, WINDOW_S = 6, 10.0
WARM_UP_S = 3.0
CLOCK_MESSAGE_BYTES = 12   # a serialized rosgraph_msgs/Clock: 4-byte length + secs + nsecs
CALLER = '/side_by_side'
HEADLESS = {'use_sim_time': 'true', 'gui': 'false', 'output': 'log', 'real_time_factor': '1'}


class Launch(object):
    """tutorial.launch of ``checkout`` (None: this one) with ``args`` on a master of its own."""

    def __init__(self, name, checkout=None, args=None):
        import rosgraph
        self.name, self.checkout = name, checkout
        port = free_port()
        self.env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port)
        launch_args = dict(HEADLESS, **(args or {}))
        self.process = subprocess.Popen(
            self._command('roslaunch', '-p', str(port), 'tutorial_controller', 'tutorial.launch',
                          *['%s:=%s' % kv for kv in sorted(launch_args.items())]),
            env=self.env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        self.master = rosgraph.Master(CALLER, master_uri=self.env['ROS_MASTER_URI'])
        self.nodes = {}

    def _command(self, *command):
        return ([os.path.join(self.checkout, 'tools', 'env.sh')] if self.checkout else []) + list(command)

    def _node_pids(self):
        import psutil
        names = {node for _, nodes in sum(self.master.getSystemState(), []) for node in nodes}
        pids = {}
        for node in names - {'/rosout'}:
            code, _, pid = xmlrpc.client.ServerProxy(self.master.lookupNode(node)).getPid(CALLER)
            if code == 1:
                pids[node] = psutil.Process(pid)
        return pids

    def wait_up(self, timeout=120.0):
        """True once its simulator, server and client run (each registered with the master)."""
        def up():
            try:
                self.nodes = self._node_pids()
            except Exception:   # the master or a node not up yet
                return False
            return {'/servo_sim', '/TutorialServer', '/TutorialClient'} <= set(self.nodes)
        return wait_until(up, timeout, 0.5)

    def send_goal(self, position):
        subprocess.run(self._command('rostopic', 'pub', '-1', '/cmd_pos', 'std_msgs/Float64',
                                     'data: %r' % float(position)),
                       env=self.env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=60)

    def sim_seconds(self):
        """Simulated time so far: the /clock messages servo_sim published, at its delivered clock rate."""
        if not hasattr(self, '_clock_period_s'):
            physics = float(self.master.getParam('/servo_sim/physics_rate'))
            rate = Schedule(float(self.master.getParam('/servo_sim/clock_rate')), 1.0 / physics).rate_hz
            self._clock_period_s = 1.0 / rate
        code, _, (published, _, _) = xmlrpc.client.ServerProxy(
            self.master.lookupNode('/servo_sim')).getBusStats(CALLER)
        sent = next(data for topic, data, _ in published if topic == '/clock')
        return sent / CLOCK_MESSAGE_BYTES * self._clock_period_s

    def cpu_seconds(self):
        return {node: sum(process.cpu_times()[:2]) for node, process in self.nodes.items()}

    def stop(self):
        stop_process(self.process)


def run(launches, windows=WINDOWS, window_s=WINDOW_S, goal=1.0):
    """``launches``: [(name, checkout or None, {arg: value})]; starts them all, then measures."""
    running = [Launch(*spec) for spec in launches]
    try:
        for launch in running:
            if not launch.wait_up():
                raise RuntimeError('%s: its nodes did not come up' % launch.name)
        for launch in running:
            launch.send_goal(goal)
        time.sleep(WARM_UP_S)
        figures = {launch.name: {'cpu_percent': {}, 'sim_cpu_ms_per_sim_s': [], 'real_time_factor': []}
                   for launch in running}
        ratios = []
        for _ in range(windows):
            before = [(launch.sim_seconds(), launch.cpu_seconds()) for launch in running]
            start = time.perf_counter()
            time.sleep(window_s)
            wall = time.perf_counter() - start
            after = [(launch.sim_seconds(), launch.cpu_seconds()) for launch in running]
            per_sim_s = []
            for launch, (sim0, cpu0), (sim1, cpu1) in zip(running, before, after):
                mine = figures[launch.name]
                for node in cpu1:
                    mine['cpu_percent'].setdefault(node, []).append(round(100 * (cpu1[node] - cpu0[node]) / wall, 2))
                sim = sim1 - sim0
                per_sim_s.append((cpu1['/servo_sim'] - cpu0['/servo_sim']) / sim if sim > 0 else float('nan'))
                mine['sim_cpu_ms_per_sim_s'].append(round(1000 * per_sim_s[-1], 1))
                mine['real_time_factor'].append(round(sim / wall, 3))
            ratios.append([round(value / per_sim_s[0], 3) for value in per_sim_s])
        return {'window_s': window_s, 'launches': figures,
                'sim_cpu_per_sim_s_ratio_to_%s' % running[0].name: {
                    launch.name: [window[k] for window in ratios] for k, launch in enumerate(running)},
                'load_average_1min': round(os.getloadavg()[0], 2)}
    finally:
        for launch in running:
            launch.stop()


def parse(spec):
    """NAME=[CHECKOUT][:ARG:=VALUE ...] -> (name, checkout or None, {arg: value})."""
    name, _, rest = spec.partition('=')
    checkout, _, args = rest.partition(':')
    return name, os.path.abspath(checkout) if checkout else None, dict(a.split(':=', 1) for a in args.split())


def main(argv=None):
    import argparse
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--windows', type=int, default=WINDOWS)
    parser.add_argument('--window', type=float, default=WINDOW_S, help='wall s')
    parser.add_argument('launches', nargs='+', metavar='NAME=[CHECKOUT][:ARG:=VALUE ...]')
    options = parser.parse_args(argv)
    print(json.dumps(run([parse(s) for s in options.launches], options.windows, options.window), indent=1))


if __name__ == '__main__':
    sys.exit(main())
