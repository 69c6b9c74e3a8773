"""The chapter's PID steps on ROS 2 match the ROS 1 port's: the same set-points through each middleware's
client, server and servo simulator (the same simulation code, on sim time), each step compared from the
server's own first control step of its goal (aligned within ``step_compare.ALIGN_S``, the accuracy of ROS 2's
dating): within ``step_compare.MATCH_RMS`` (0.02 rad) RMS per step.

The ROS 2 run starts its nodes through the ROS 2 launcher (``ros2.launch tutorial``, the same node set as
tutorial.launch); the ROS 1 run is tutorial.launch on a master of its own (``lab.step_trace``, under the
ROS 1 venv). One after the other, on the product's defaults."""
import json
import os
import subprocess
import sys

from conftest import ros1_command
from tutorial_controller.lab import step_compare

# The product's defaults: real time, a 1 kHz /clock, on both sides.
RTF, HOLD_S, CLOCK_RATE = 1.0, 5.0, 1000


def test_pid_steps_match_the_ros1_port(logs):
    ros2_trace, ros1_trace = os.path.join(logs, 'pid_ros2.json'), os.path.join(logs, 'pid_ros1.json')
    ros2 = subprocess.run([sys.executable, '-m', 'tutorial_controller.lab.ros2_step_trace', 'tutorial', '--rtf',
                           str(RTF), '--hold', str(HOLD_S), '--clock-rate', str(CLOCK_RATE), '--out', ros2_trace,
                           '--log-dir', logs],
                          capture_output=True, text=True, timeout=180)
    assert ros2.returncode == 0, ros2.stderr[-3000:]
    command, env = ros1_command('python', '-m', 'tutorial_controller.lab.step_trace', 'tutorial.launch', '--rtf',
                                str(RTF), '--hold', str(HOLD_S), '--clock-rate', str(CLOCK_RATE), '--out', ros1_trace)
    ros1 = subprocess.run(command, env=env, capture_output=True, text=True, timeout=180)
    assert ros1.returncode == 0, ros1.stderr[-3000:]
    a, b = step_compare.load(ros1_trace), step_compare.load(ros2_trace)
    assert len(a['starts']) == len(b['starts']) == len(a['setpoints']), (a['starts'], b['starts'])
    rows = step_compare.compare(a, b)
    for row in rows:
        print('step to %+.1f rad over %.2f s: RMS %.4f rad, largest %.4f rad (%d samples, aligned by %+.3f s)' % (
            row['setpoint'], row['seconds'], row['rms_rad'], row['max_rad'], row['samples'], row['shift_s']))
    with open(os.path.join(logs, 'pid_step_match.json'), 'w') as out:
        json.dump(rows, out, indent=1)
    assert all(row['samples'] >= 0.9 * (row['seconds'] - 0.1) / step_compare.COMPARE_DT_S for row in rows)
    assert all(row['rms_rad'] <= step_compare.MATCH_RMS for row in rows), rows
    # and they are steps: each run comes to its set-point (the chapter's PID's slow mode leaves about 0.1 rad
    # 5 s into the 3 rad step)
    for trace in (a, b):
        for index, setpoint in enumerate(trace['setpoints']):
            end = trace['starts'][index] + step_compare.step_length(trace, index) - 0.05
            last = [p for t, p in trace['encoder'] if t <= end][-1]
            assert abs(last - setpoint) <= 0.15, (trace['middleware'], setpoint, last)
