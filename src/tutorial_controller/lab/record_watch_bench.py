"""Bench ``record_watch_cost``: what recording and watching a run cost the controller, on ROS 1 and ROS 2
side by side in one run.

Both at once, each with its own simulator at real time, its server and its client, one goal held: ROS 1's
tutorial.launch on the bench's master (measured here), ROS 2's launcher scenario ``tutorial`` (measured by
``lab.ros2_record_watch_bench`` under ``tools/ros2_env.sh``), on the same schedule of four windows of
``WINDOW_S``: nothing more (``baseline``), the recorder (ROS 1: ``rosbag record`` of the launch file's
topics; ROS 2: ``ros2.recorder`` of the same topics by their ROS 2 names), the Foxglove bridge (node
``foxglove_bridge``, a ``lab.foxglove_client`` subscribed to /control/error and the encoder) and the
dashboard (node ``dashboard``, one headless chromium on its page), each added node started before its
window and stopped after it. Per window: the server's step periods (ROS 1: its action feedback stamps, sim
time at 1x; ROS 2: its DDS send times), its CPU, and the added node's CPU (% of a core). The ratios: each
window's figure over the same flavour's baseline, and ROS 2's added node's CPU over ROS 1's::

    tools/env.sh rosrun tutorial_controller bench record_watch_cost
"""
import json
import os
import shutil
import subprocess
import tempfile
import threading
import time

from tutorial_controller.lab.processes import Running, free_port, start_launch, start_process, stop_process, wait_until
from tutorial_controller.record.topics import ros1_topics
from tutorial_controller.resources import package_file

WINDOW_S = 30.0
SETTLE_S = 3.0    # wall s an added node has to start (and connect) before its window
WINDOWS = ('recorder', 'foxglove_bridge', 'dashboard')


def ros1_side(window_s=WINDOW_S):
    import rospy
    from std_msgs.msg import Float64
    from tutorial_controller.lab.dashboard_bench import HeadlessChromium
    from tutorial_controller.lab.foxglove_client import FoxgloveClient
    from tutorial_controller.lab.servo_bench import Arrivals, feedback_stamp, node_process, summary_ms
    work = tempfile.mkdtemp(prefix='record_watch_bench_')
    figures = {}
    with Running(start_launch('tutorial.launch', real_time_factor='1')):
        cmd_pos = rospy.Publisher('/cmd_pos', Float64, queue_size=10)
        if not wait_until(lambda: cmd_pos.get_num_connections() > 0, 90.0):
            raise RuntimeError('no client on /cmd_pos')
        server = node_process('/TutorialServer')
        feedback = Arrivals('/pid_control/feedback', rospy.AnyMsg, feedback_stamp)
        # the goal held through every window (sent again until it runs: a first message can be lost)
        while not wait_until(lambda: feedback.items, 1.0):
            cmd_pos.publish(Float64(0.5))
        time.sleep(SETTLE_S)

        def measure(extra=None):
            start, cpu0, t0 = time.perf_counter(), server.cpu_times(), time.perf_counter()
            extra0 = extra.cpu_times() if extra else None
            time.sleep(window_s)
            wall = time.perf_counter() - t0
            cpu1, extra1 = server.cpu_times(), extra.cpu_times() if extra else None
            stamps = [stamp for _, stamp in feedback.since(start)]
            periods = [b - a for a, b in zip(stamps, stamps[1:])]
            result = {'seconds': round(wall, 1), 'server_step_period': summary_ms(periods) if periods else None,
                      'server_steps_per_s': round(len(stamps) / wall, 1),
                      'server_cpu_percent_of_a_core': round(100 * (cpu1.user + cpu1.system - cpu0.user - cpu0.system) / wall, 2),
                      'load_average_1min': round(os.getloadavg()[0], 2)}
            if extra:
                result['added_node_cpu_percent_of_a_core'] = round(
                    100 * (extra1.user + extra1.system - extra0.user - extra0.system) / wall, 2)
            return result
        try:
            figures['baseline'] = measure()

            recorder = start_process(['rosrun', 'rosbag', 'record', '__name:=bench_record', '-O',
                                      os.path.join(work, 'run.bag')] + ros1_topics('tutorial.launch'))
            time.sleep(SETTLE_S)
            figures['recorder'] = measure(node_process('/bench_record'))
            stop_process(recorder)

            port = free_port()
            bridge = start_process(['rosrun', 'tutorial_controller', 'foxglove_bridge', '__name:=bench_foxglove',
                                    '_port:=%d' % port])
            if not wait_until(lambda: rospy.has_param('/bench_foxglove/url'), 60):
                raise RuntimeError('the Foxglove bridge never started')
            client = FoxgloveClient('ws://127.0.0.1:%d' % port, timeout=60)
            for topic in ('/control/error', '/sensor/encoder/servo'):
                client.subscribe(topic)
            done = threading.Event()
            reader = threading.Thread(target=lambda: client.wait_for(done.is_set, timeout=window_s + 60), daemon=True)
            time.sleep(SETTLE_S)
            client.data.clear()
            reader.start()
            figures['foxglove_bridge'] = measure(node_process('/bench_foxglove'))
            done.set()
            reader.join(10)
            figures['foxglove_bridge']['client_messages_per_s'] = round(len(client.data) / window_s, 1)
            stop_process(bridge)

            port = free_port()
            dashboard = start_process(['rosrun', 'tutorial_controller', 'dashboard', '__name:=bench_dashboard',
                                       '_port:=%d' % port])
            if not wait_until(lambda: rospy.has_param('/bench_dashboard/url'), 60):
                raise RuntimeError('the dashboard never started')
            with HeadlessChromium() as chromium:
                page = chromium.context.new_page()
                page.goto('http://127.0.0.1:%d/' % port)
                page.wait_for_selector('#conn.connected')
                time.sleep(SETTLE_S)
                figures['dashboard'] = measure(node_process('/bench_dashboard'))
            stop_process(dashboard)
        finally:
            feedback.close()
            cmd_pos.unregister()
            shutil.rmtree(work, ignore_errors=True)
    return figures


def ratios(side):
    """Each window's figures over the same flavour's baseline."""
    base = side['baseline']
    out = {}
    for name in WINDOWS:
        w = side[name]
        out[name] = {
            'step_period_median': round(w['server_step_period']['median_ms'] / base['server_step_period']['median_ms'], 3),
            'step_period_p99': round(w['server_step_period']['p99_ms'] / base['server_step_period']['p99_ms'], 3),
            'server_cpu': round(w['server_cpu_percent_of_a_core'] / base['server_cpu_percent_of_a_core'], 3),
            'added_node_cpu_to_server_cpu': round(w['added_node_cpu_percent_of_a_core'] / w['server_cpu_percent_of_a_core'], 3)}
    return out


def run(window_s=WINDOW_S):
    out = tempfile.NamedTemporaryFile(suffix='.json', delete=False).name
    env = {k: v for k, v in os.environ.items() if k not in ('PYTHONPATH', 'VIRTUAL_ENV')}
    ros2 = subprocess.Popen([package_file('tools', 'ros2_env.sh'), 'python', '-m',
                             'tutorial_controller.lab.ros2_record_watch_bench', '--window', str(window_s), '--out', out],
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        ros1 = ros1_side(window_s)
    finally:
        _, err = ros2.communicate(timeout=600)
    if ros2.returncode != 0:
        raise RuntimeError('the ROS 2 side failed: %s' % err[-2000:])
    with open(out) as stream:
        ros2_figures = json.load(stream)
    os.unlink(out)
    added = {name: round(ros2_figures[name]['added_node_cpu_percent_of_a_core'] /
                         ros1[name]['added_node_cpu_percent_of_a_core'], 3) for name in WINDOWS}
    return {'ros1': ros1, 'ros2': ros2_figures,
            'ratio_to_baseline': {'ros1': ratios(ros1), 'ros2': ratios(ros2_figures)},
            'ratio_ros2_to_ros1_added_node_cpu': added}
