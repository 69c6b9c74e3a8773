"""The ROS 2 side of the bench ``record_watch_cost`` (``lab.record_watch_bench`` runs it beside the ROS 1
side, under ``tools/ros2_env.sh``): the ROS 2 launcher's ``tutorial`` scenario at real time, one goal held,
then four windows of ``WINDOW_S`` each: nothing more (``baseline``), the recorder (``ros2.recorder`` on the
launch file's topics), the Foxglove bridge (``ros2.foxglove_bridge``, a client of ``lab.foxglove_client``
subscribed to /control/error and the encoder, its messages read on a thread of its own) and the dashboard
(``ros2.dashboard.node``, one headless chromium on its page), each started before its window and stopped
after it. Per window: the server's step periods (its own send times: DDS's source timestamps of
/control/error), its CPU, and the added node's CPU (% of a core, from /proc). Prints JSON.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time

from tutorial_controller.lab.latency_figures import summary_ms
from tutorial_controller.lab.ros2_bench import proc_cpu_s
from tutorial_controller.lab.step_compare import wait_until
from tutorial_controller.record.topics import ros2_topics

WINDOW_S = 30.0
SETTLE_S = 3.0   # wall s an added node has to start (and its subscriptions to match) before its window


def free_port():
    import socket
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def node_process(module, params, log_dir):
    args = [sys.executable, '-m', module, '--ros-args'] + [a for name, value in params for a in ('-p', '%s:=%s' % (name, value))]
    log = open(os.path.join(log_dir, module.rsplit('.', 1)[-1] + '.log'), 'w')
    return subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT)


def connected(connect, patience=60.0):
    """What ``connect()`` gives once the node it reaches listens (it starts listening after rclpy is up)."""
    deadline = time.monotonic() + patience
    while True:
        try:
            return connect()
        except ConnectionRefusedError:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.5)


def stop(process):
    process.send_signal(2)
    try:
        process.wait(10)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()


class Window(object):
    """The server's step periods and CPU, and an added process's CPU, over one window."""

    def __init__(self, server, errors, lock):
        self.server, self.errors, self.lock = server, errors, lock

    def measure(self, seconds, extra=None):
        since = time.time_ns()
        cpu0, extra0, t0 = proc_cpu_s(self.server), proc_cpu_s(extra) if extra else None, time.perf_counter()
        time.sleep(seconds)
        wall = time.perf_counter() - t0
        cpu1, extra1 = proc_cpu_s(self.server), proc_cpu_s(extra) if extra else None
        with self.lock:
            stamps = sorted(source for source in self.errors if since <= source)
        periods = [(b - a) * 1e-9 for a, b in zip(stamps, stamps[1:])]
        figures = {'seconds': round(wall, 1), 'server_step_period': summary_ms(periods) if periods else None,
                   'server_steps_per_s': round(len(stamps) / wall, 1),
                   'server_cpu_percent_of_a_core': round(100 * (cpu1 - cpu0) / wall, 2),
                   'load_average_1min': round(os.getloadavg()[0], 2)}
        if extra:
            figures['added_node_cpu_percent_of_a_core'] = round(100 * (extra1 - extra0) / wall, 2)
        return figures


def run(window_s=WINDOW_S, log_dir=None):
    import rclpy
    from geometry_msgs.msg import Vector3
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from std_msgs.msg import Float64
    from tutorial_controller.lab.dashboard_bench import HeadlessChromium
    from tutorial_controller.lab.foxglove_client import FoxgloveClient
    from tutorial_controller.ros2 import launch as ros2_launch, qos
    from tutorial_controller.ros2.node import Spinner
    log_dir = log_dir or tempfile.mkdtemp(prefix='record_watch_bench_')
    work = tempfile.mkdtemp(prefix='record_watch_bench_bag_')
    rclpy.init(args=[])
    node = rclpy.create_node('record_watch_bench')
    lock, errors = threading.Lock(), []

    def on_error(m, info):
        with lock:
            errors.append(info['source_timestamp'])
    node.create_subscription(Vector3, '/control/error', on_error,
                             QoSProfile(depth=10000, reliability=ReliabilityPolicy.RELIABLE))
    cmd_pos = node.create_publisher(Float64, '/cmd_pos', qos.commands())
    spinner = Spinner(node)
    values = ros2_launch.arguments('tutorial', ['real_time_factor:=1', 'output:=log'])
    launch = ros2_launch.Launch(ros2_launch.SCENARIOS['tutorial'][2](values), 'log', log_dir)
    window = Window(dict(launch.processes)['TutorialServer'].pid, errors, lock)
    figures = {}
    try:
        if not wait_until(lambda: cmd_pos.get_subscription_count() > 0 and node.count_publishers('/control/error'), 90):
            raise RuntimeError('no client on /cmd_pos')
        # the goal held through every window (sent again until it runs: a first message can be lost)
        while not wait_until(lambda: errors, 1.0):
            cmd_pos.publish(Float64(data=0.5))
        time.sleep(SETTLE_S)
        figures['baseline'] = window.measure(window_s)

        recorder = node_process('tutorial_controller.ros2.recorder',
                                [('bag', os.path.join(work, 'bag')), ('topics', "'%s'" % ' '.join(ros2_topics('tutorial.launch'))),
                                 ('use_sim_time', 'true')], log_dir)
        time.sleep(SETTLE_S)
        figures['recorder'] = window.measure(window_s, recorder.pid)
        stop(recorder)

        port = free_port()
        bridge = node_process('tutorial_controller.ros2.foxglove_bridge',
                              [('port', port), ('use_sim_time', 'true')], log_dir)
        client = connected(lambda: FoxgloveClient('ws://127.0.0.1:%d' % port, timeout=60))
        for topic in ('/control/error', '/sensor/encoder/servo'):
            client.subscribe(topic)
        done = threading.Event()
        reader = threading.Thread(target=lambda: client.wait_for(done.is_set, timeout=window_s + 60), daemon=True)
        time.sleep(SETTLE_S)
        client.data.clear()
        # the client's own loop runs on this thread's client object: it reads on the reader thread only
        reader.start()
        figures['foxglove_bridge'] = window.measure(window_s, bridge.pid)
        done.set()
        reader.join(10)
        figures['foxglove_bridge']['client_messages_per_s'] = round(len(client.data) / window_s, 1)
        stop(bridge)

        port = free_port()
        dashboard = node_process('tutorial_controller.ros2.dashboard.node',
                                 [('port', port), ('use_sim_time', 'true')], log_dir)
        with HeadlessChromium() as chromium:
            page = chromium.context.new_page()
            deadline = time.monotonic() + 60
            while True:   # the dashboard listens once the server's parameters are read
                try:
                    page.goto('http://127.0.0.1:%d/' % port)
                    break
                except Exception:
                    if time.monotonic() > deadline:
                        raise
                    time.sleep(0.5)
            page.wait_for_selector('#conn.connected')
            time.sleep(SETTLE_S)
            figures['dashboard'] = window.measure(window_s, dashboard.pid)
        stop(dashboard)
    finally:
        launch.stop()
        spinner.stop(timeout=2.0)
        node.destroy_node()
        rclpy.try_shutdown()
        shutil.rmtree(work, ignore_errors=True)
    return figures


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--window', type=float, default=WINDOW_S)
    parser.add_argument('--out', required=True)
    parser.add_argument('--log-dir', default=None)
    args = parser.parse_args(argv if argv is not None else sys.argv[1:])
    figures = run(args.window, args.log_dir)
    with open(args.out, 'w') as out:
        json.dump(figures, out, indent=1)


if __name__ == '__main__':
    main()
