"""Bench ``ros2_against_ros1``: the PID server on ROS 2 against the ROS 1 port, side by side in one run.

Both at once, each with its own simulator at real time (a 1 kHz /clock), its server and its client: ROS 1's
tutorial.launch on the bench's master (measured here), ROS 2's launcher scenario ``tutorial`` (measured by
``lab.ros2_bench`` under ``tools/ros2_env.sh``), on the same schedule: ``IDLE_S`` without a goal (server
CPU), ``SWITCHES`` goal switches through the client (/cmd_pos publish to the first /control/error with the
new set-point, at the measuring process: median, p99), then ``GOAL_S`` with one goal held (the server's step
periods from its own stamps: ROS 1's action feedback stamps, ROS 2's DDS send times; its CPU; its RSS at
the start and the end). The ratios are ROS 2's figure over ROS 1's, measured in the same windows.
"""
import json
import os
import subprocess
import tempfile
import time

from tutorial_controller.lab.processes import Running, start_launch, wait_until
from tutorial_controller.resources import package_file

SWITCHES, IDLE_S, GOAL_S = 40, 20.0, 60.0
RATE_HZ = 100.0   # the servers' default control rate


def ros1_side(switches=SWITCHES, idle_s=IDLE_S, goal_s=GOAL_S):
    import rospy
    from std_msgs.msg import Float64
    from tutorial_controller.lab.servo_bench import (Arrivals, feedback_stamp, node_process, summary_ms,
                                                     switch_latencies)
    with Running(start_launch('tutorial.launch', real_time_factor='1')):
        cmd_pos = rospy.Publisher('/cmd_pos', Float64, queue_size=10)
        if not wait_until(lambda: cmd_pos.get_num_connections() > 0, 90.0):
            raise RuntimeError('no client on /cmd_pos')
        server = node_process('/TutorialServer')
        time.sleep(3.0)
        cpu0, t0 = server.cpu_times(), time.perf_counter()
        time.sleep(idle_s)
        cpu1 = server.cpu_times()
        idle_cpu = (cpu1.user + cpu1.system - cpu0.user - cpu0.system) / (time.perf_counter() - t0)
        latencies, _ = switch_latencies(switches)
        feedback = Arrivals('/pid_control/feedback', rospy.AnyMsg, feedback_stamp)
        time.sleep(1.5)
        cpu0, rss0, t0 = server.cpu_times(), server.memory_info().rss, time.perf_counter()
        start = time.perf_counter()
        time.sleep(goal_s)
        cpu1, rss1 = server.cpu_times(), server.memory_info().rss
        goal_cpu = (cpu1.user + cpu1.system - cpu0.user - cpu0.system) / (time.perf_counter() - t0)
        stamps = [stamp for t, stamp in feedback.since(start)]
        feedback.close()
        cmd_pos.unregister()
    periods = [b - a for a, b in zip(stamps, stamps[1:])]
    span_periods = int(round((stamps[-1] - stamps[0]) * RATE_HZ)) + 1 if len(stamps) > 1 else None
    kept = round(100.0 * min(len(stamps), span_periods) / span_periods, 2) if span_periods else None
    return {'server_steps_kept_percent_goal_held': kept,
            'switch_latency': summary_ms(latencies), 'server_step_period_goal_held': summary_ms(periods),
            'server_steps_per_s_goal_held': round(len(stamps) / goal_s, 1),
            'server_cpu_percent_no_goal': round(100 * idle_cpu, 2), 'server_cpu_percent_goal_held': round(100 * goal_cpu, 2),
            'server_rss_mb_start': round(rss0 / 2 ** 20, 3), 'server_rss_mb_end': round(rss1 / 2 ** 20, 3),
            'server_rss_growth_mb': round((rss1 - rss0) / 2 ** 20, 3), 'goal_window_s': goal_s}


def run():
    out = tempfile.NamedTemporaryFile(suffix='.json', delete=False).name
    env = {k: v for k, v in os.environ.items() if k not in ('PYTHONPATH', 'VIRTUAL_ENV')}
    ros2 = subprocess.Popen([package_file('tools', 'ros2_env.sh'), 'python', '-m', 'tutorial_controller.lab.ros2_bench',
                             '--switches', str(SWITCHES), '--idle', str(IDLE_S), '--goal', str(GOAL_S), '--out', out],
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        ros1 = ros1_side()
    finally:
        _, err = ros2.communicate(timeout=300)
    if ros2.returncode != 0:
        raise RuntimeError('the ROS 2 side failed: %s' % err[-2000:])
    with open(out) as stream:
        ros2_figures = json.load(stream)
    os.unlink(out)

    def ratio(a, b):
        return round(b / a, 3) if a else None
    ratios = {
        'switch_latency_median': ratio(ros1['switch_latency']['median_ms'], ros2_figures['switch_latency']['median_ms']),
        'switch_latency_p99': ratio(ros1['switch_latency']['p99_ms'], ros2_figures['switch_latency']['p99_ms']),
        'step_period_p99': ratio(ros1['server_step_period_goal_held']['p99_ms'],
                                 ros2_figures['server_step_period_goal_held']['p99_ms']),
        'cpu_no_goal': ratio(ros1['server_cpu_percent_no_goal'], ros2_figures['server_cpu_percent_no_goal']),
        'cpu_goal_held': ratio(ros1['server_cpu_percent_goal_held'], ros2_figures['server_cpu_percent_goal_held']),
        'rss_end': ratio(ros1['server_rss_mb_end'], ros2_figures['server_rss_mb_end'])}
    targets = {   # ROS 2 at or under the chapter's C++ original, measured against the same ROS 1 port
        'cpu_no_goal_at_most': 2.4, 'cpu_goal_held_at_most': 1.7, 'switch_latency_median_at_most': 2.0}
    return {'ros1': ros1, 'ros2': ros2_figures, 'ratio_ros2_to_ros1': ratios, 'ratio_targets': targets,
            'load_average_1min_at_end': round(os.getloadavg()[0], 2)}
