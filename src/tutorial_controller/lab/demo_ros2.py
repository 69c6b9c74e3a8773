"""``make demo-ros2``: the chapter's PID (Fig. 11) and fuzzy (Fig. 20) steps on ROS 2, each drawn on one figure
with the ROS 1 port's run of the same set-points (``lab.step_compare``)::

    tools/env.sh python -m tutorial_controller.lab.demo_ros2 [--rtf 2] [--hold 10] [--out DIR] [pid|fuzzy ...]

For each experiment: the ROS 1 run (``lab.step_trace``: the launch file on a master of its own) and the ROS 2
run (``lab.ros2_step_trace`` under ``tools/ros2_env.sh``: the ROS 2 launcher's scenario), one after the
other; then ``<label>_ros1_ros2.png`` (both positions and errors against the time since each run's first
step) and ``<label>_ros1_ros2.json`` (both traces' per-step RMS difference) under ``output/demo_ros2/``.
Exit status 0 when every step matches within ``step_compare.MATCH_RMS``.
"""
import argparse
import json
import os
import subprocess
import sys

from tutorial_controller.lab import step_compare
from tutorial_controller.lab.servo_experiment import PID_HOLD_S
from tutorial_controller.resources import output_dir, package_file

EXPERIMENTS = [('pid', 'tutorial.launch', 'tutorial'), ('fuzzy', 'fuzzycontrol.launch', 'fuzzycontrol')]


def ros2_command(*command):
    """``tools/ros2_env.sh`` with the ROS 1 environment's Python path taken out."""
    env = {k: v for k, v in os.environ.items() if k not in ('PYTHONPATH', 'VIRTUAL_ENV')}
    return [package_file('tools', 'ros2_env.sh')] + list(command), env


def run(label, launch_file, scenario, rtf, hold, out):
    ros1, ros2 = os.path.join(out, '%s_ros1.json' % label), os.path.join(out, '%s_ros2.json' % label)
    subprocess.run([sys.executable, '-m', 'tutorial_controller.lab.step_trace', launch_file, '--rtf', str(rtf),
                    '--hold', str(hold), '--out', ros1], check=True)
    command, env = ros2_command('python', '-m', 'tutorial_controller.lab.ros2_step_trace', scenario, '--rtf',
                                str(rtf), '--hold', str(hold), '--out', ros2)
    subprocess.run(command, env=env, check=True)
    a, b = step_compare.load(ros1), step_compare.load(ros2)
    rows = step_compare.compare(a, b)
    png = os.path.join(out, '%s_ros1_ros2.png' % label)
    step_compare.plot_overlay([a, b], '%s: ROS 1 (%s) and ROS 2 (ros2.launch %s), setpoints %s rad' % (
        label, launch_file, scenario, a['setpoints']), png)
    with open(os.path.join(out, '%s_ros1_ros2.json' % label), 'w') as stream:
        json.dump(rows, stream, indent=1)
    print('\n== %s: ROS 2 against ROS 1, per step' % label)
    for row in rows:
        print('  step to %+.1f rad: RMS %.4f rad, largest %.4f rad over %.2f s (aligned by %+.3f s)' % (
            row['setpoint'], row['rms_rad'], row['max_rad'], row['seconds'], row['shift_s']))
    print('plot: %s' % png)
    return all(row['rms_rad'] <= step_compare.MATCH_RMS for row in rows)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('labels', nargs='*', help='pid, fuzzy (default: both)')
    parser.add_argument('--rtf', type=float, default=2.0)
    parser.add_argument('--hold', type=float, default=PID_HOLD_S)
    parser.add_argument('--out', default=output_dir('demo_ros2'))
    args = parser.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    ok = True
    for label, launch_file, scenario in EXPERIMENTS:
        if not args.labels or label in args.labels:
            ok = run(label, launch_file, scenario, args.rtf, args.hold, args.out) and ok
    sys.exit(0 if ok else 1)


if __name__ == '__main__':
    main()
