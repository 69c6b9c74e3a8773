"""Benchmarks that print what they measured, as JSON (not timed tests).

``rosrun tutorial_controller bench [name ...]`` runs the benches of ``BENCHES`` (all, or those named)
against a private ROS master, each launching what it needs and stopping it after. Every bench is a
function returning a dict of measured figures; a new bench is appended to ``BENCHES``. The figures are
wall-clock, on whatever else the machine is running: noisy on a shared machine, so compare ratios taken
in the same run. The JSON is also written to ``output/bench/bench.json`` of the checkout.
"""
import json
import os
import sys

from tutorial_controller.lab import dashboard_bench, fuzzy_bench, servo_bench
from tutorial_controller.lab.processes import RosSession
from tutorial_controller.resources import output_dir


def air2_sim_real_time_factor():
    """AIR-2 simulator headless (air2_sim.launch, unpaced, every topic at its rate): real-time factor,
    CPU per simulated second, bare physics."""
    from tutorial_controller.lab.air2_sim_bench import bench_air2_sim
    return bench_air2_sim()


def air2_control_tick():
    """AIR-2 scheduled fuzzy control, one 100 Hz tick (switcher, sequencer, the 8 active of 24 fuzzy
    controllers) against the same eight evaluations with stock scikit-fuzzy."""
    from tutorial_controller.lab import air2_control_bench
    return air2_control_bench.run(launch=False)


def air2_launch_real_time_factor():
    """The whole AIR-2 launch (simulator, odometry, server) headless on sim time with a free-motion goal,
    unpaced and paced at 5x: achieved real-time factor and control steps per simulated second."""
    from tutorial_controller.lab import air2_control_bench
    return dict(air2_control_bench.launch_rtf(0.0), **air2_control_bench.launch_rtf(5.0))


def server_cpu_against_floor():
    """CPU of a bare rospy /clock node (the floor), the stock execute-callback server, TutorialServer and
    FuzzyServer, tuned and with ~transport_tuning false, side by side on one 1 kHz clock, no goal then a
    goal held; ratios to the floor measured in the same window, against the targets."""
    from tutorial_controller.lab import cpu_bench
    return cpu_bench.run()


def tuning_features():
    """What each feature of the transport tuning buys a control server: TutorialServer tuned, plain, and
    with one feature off at a time, side by side on one 1 kHz clock, no goal then a goal held."""
    from tutorial_controller.lab import cpu_bench
    return cpu_bench.tuning_features()


def ros2_against_ros1():
    """The PID server on ROS 2 (rclpy, Fast DDS) against the ROS 1 port, both at once at real time on a
    1 kHz /clock: goal-switch latency through the client, the server's step period with a goal held, its
    CPU without and with a goal, its RSS over GOAL_S; ROS 2's figures as ratios to ROS 1's."""
    from tutorial_controller.lab import ros1_ros2_bench
    return ros1_ros2_bench.run()


def record_watch_cost():
    """What recording and watching cost the PID server on ROS 1 and ROS 2 at once: its step periods and CPU
    with nothing more, with the recorder, with the Foxglove bridge and a client, with the dashboard and a
    page; the added node's CPU beside the server's; ratios to each flavour's baseline and ROS 2 to ROS 1."""
    from tutorial_controller.lab import record_watch_bench
    return record_watch_bench.run()


BENCHES = servo_bench.BENCHES + fuzzy_bench.BENCHES + [
    ('server_cpu_against_floor', server_cpu_against_floor),
    ('tuning_features', tuning_features),
    ('air2_sim_real_time_factor', air2_sim_real_time_factor),
    ('air2_control_tick', air2_control_tick),
    ('air2_launch_real_time_factor', air2_launch_real_time_factor),
    ('ros2_against_ros1', ros2_against_ros1),
    ('record_watch_cost', record_watch_cost),
] + dashboard_bench.BENCHES


def main(argv=None):
    import rospy
    names = rospy.myargv(argv if argv is not None else sys.argv)[1:]
    known = [name for name, _ in BENCHES]
    unknown = [n for n in names if n not in known]
    if unknown:
        sys.exit('bench: unknown %s; known: %s' % (unknown, known))
    master = RosSession('bench', use_sim_time=False)
    figures, failed = {}, False
    try:
        for name, bench in BENCHES:
            if names and name not in names:
                continue
            print('bench: running %s ...' % name, file=sys.stderr)
            try:
                figures[name] = dict(bench(), what=' '.join(bench.__doc__.split()),
                                     load_average_1min=round(os.getloadavg()[0], 2))
            except Exception as error:   # one broken bench must not hide the others' figures
                figures[name] = {'error': str(error)}
                failed = True
    finally:
        rospy.signal_shutdown('bench done')
        master.stop()
    text = json.dumps(figures, indent=2)
    print(text)
    out_dir = output_dir('bench')
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, 'bench.json'), 'w') as out:
        out.write(text + '\n')
    sys.exit(1 if failed else 0)
