"""The ROS 2 side of the bench ``ros2_against_ros1`` (``lab.ros1_ros2_bench`` runs it beside the ROS 1
side, under ``tools/ros2_env.sh``): the ROS 2 launcher's ``tutorial`` scenario at real time (a 1 kHz
/clock), then the same schedule as the ROS 1 side: ``IDLE_S`` without a goal, ``SWITCHES`` goal switches
through the client, ``GOAL_S`` with one goal held. Prints JSON: the switch latencies (the /cmd_pos publish to
the first /control/error with the new set-point, at this process), the server's step periods with the goal
held (from its own send times, DDS's source timestamps), its CPU in both windows and its RSS over the goal
window (from /proc).
"""
import argparse
import json
import os
import sys
import threading
import time

from tutorial_controller.lab.latency_figures import summary_ms
from tutorial_controller.lab.step_compare import wait_until


def proc_cpu_s(pid):
    """User + system CPU s of a process (/proc/<pid>/stat)."""
    with open('/proc/%d/stat' % pid) as stat:
        fields = stat.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def proc_rss_mb(pid):
    with open('/proc/%d/status' % pid) as status:
        for line in status:
            if line.startswith('VmRSS:'):
                return int(line.split()[1]) / 1024.0
    return None


RATE_HZ = 100.0   # the server's default control rate


def steps_kept_percent(step_walls, readings, period_ns):
    """% of the control periods of ROS time between the first and the last step that had a step: the steps'
    wall send times put on ROS time by the encoder readings sent nearest before each (ROS time runs at real
    time between two readings, 10 ms apart)."""
    if len(step_walls) < 2 or not readings:
        return None
    import bisect
    walls = [w for w, _ in readings]

    def ros_of(wall):
        k = max(0, bisect.bisect_right(walls, wall) - 1)
        return readings[k][1] + (wall - walls[k])
    span = ros_of(step_walls[-1]) - ros_of(step_walls[0])
    periods = int(round(span / period_ns)) + 1
    return round(100.0 * min(len(step_walls), periods) / periods, 2)


def run(switches, idle_s, goal_s, log_dir=None):
    import rclpy
    from geometry_msgs.msg import Vector3
    from sensor_msgs.msg import JointState
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from std_msgs.msg import Float64
    from tutorial_controller.ros2 import launch as ros2_launch, qos
    from tutorial_controller.ros2.node import Spinner
    rclpy.init(args=[])
    node = rclpy.create_node('bench')
    lock = threading.Lock()
    errors = []

    def on_error(m, info):
        with lock:
            errors.append((time.perf_counter(), info['source_timestamp'], m.x))
    node.create_subscription(Vector3, '/control/error', on_error, QoSProfile(depth=10000,
                                                                            reliability=ReliabilityPolicy.RELIABLE))
    encoder = []   # (wall ns the simulator sent it, its ROS ns): the ROS time of the server's steps

    def on_encoder(m, info):
        with lock:
            encoder.append((info['source_timestamp'], m.header.stamp.sec * 1000000000 + m.header.stamp.nanosec))
    node.create_subscription(JointState, '/sensor/encoder/servo', on_encoder,
                             QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE))
    cmd_pos = node.create_publisher(Float64, '/cmd_pos', qos.commands())
    spinner = Spinner(node)
    values = ros2_launch.arguments('tutorial', ['real_time_factor:=1', 'output:=log'])
    launch = ros2_launch.Launch(ros2_launch.SCENARIOS['tutorial'][2](values), 'log', log_dir)
    server = dict(launch.processes)['TutorialServer'].pid
    try:
        if not wait_until(lambda: cmd_pos.get_subscription_count() > 0 and node.count_publishers('/control/error'), 90):
            raise RuntimeError('no client on /cmd_pos')
        time.sleep(3.0)
        cpu0, t0 = proc_cpu_s(server), time.perf_counter()
        time.sleep(idle_s)
        idle_cpu = (proc_cpu_s(server) - cpu0) / (time.perf_counter() - t0)
        latencies = []
        for n in range(switches + 1):
            setpoint = round((0.3 + 0.005 * n) * (1 if n % 2 else -1), 4)
            sent = time.perf_counter()
            cmd_pos.publish(Float64(data=setpoint))

            def heard():
                with lock:
                    return next((t for t, _, x in errors if x == setpoint and t >= sent), None)
            if not wait_until(lambda: heard() is not None, 5.0, 0.0005):
                raise RuntimeError('setpoint %r never reached /control/error' % setpoint)
            if n:
                latencies.append(heard() - sent)
            time.sleep(0.15 + 0.0013 * (n % 8))
        time.sleep(2.0)   # the last goal is held
        cpu0, rss0, t0, since = proc_cpu_s(server), proc_rss_mb(server), time.perf_counter(), time.time_ns()
        time.sleep(goal_s)
        goal_cpu = (proc_cpu_s(server) - cpu0) / (time.perf_counter() - t0)
        rss1 = proc_rss_mb(server)
        with lock:
            stamps = sorted(source for _, source, _ in errors if source >= since)
            readings = list(encoder)
    finally:
        launch.stop()
        spinner.stop(timeout=2.0)
        node.destroy_node()
        rclpy.try_shutdown()
    periods = [(b - a) * 1e-9 for a, b in zip(stamps, stamps[1:])]
    return {'server_steps_kept_percent_goal_held': steps_kept_percent(stamps, readings, 1e9 / RATE_HZ),
            'switch_latency': summary_ms(latencies), 'server_step_period_goal_held': summary_ms(periods),
            'server_steps_per_s_goal_held': round(len(stamps) / goal_s, 1),
            'server_cpu_percent_no_goal': round(100 * idle_cpu, 2), 'server_cpu_percent_goal_held': round(100 * goal_cpu, 2),
            'server_rss_mb_start': round(rss0, 3), 'server_rss_mb_end': round(rss1, 3),
            'server_rss_growth_mb': round(rss1 - rss0, 3), 'goal_window_s': goal_s}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--switches', type=int, default=40)
    parser.add_argument('--idle', type=float, default=20.0)
    parser.add_argument('--goal', type=float, default=60.0)
    parser.add_argument('--out', required=True)
    parser.add_argument('--log-dir', default=None)
    args = parser.parse_args(argv if argv is not None else sys.argv[1:])
    figures = run(args.switches, args.idle, args.goal, args.log_dir)
    with open(args.out, 'w') as out:
        json.dump(figures, out, indent=1)


if __name__ == '__main__':
    main()
