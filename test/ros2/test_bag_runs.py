"""Runs from bags: the lab's figures of a recorded run are those of the same run live. A short run of the
chapter's PID steps is recorded (ROS 1: the launch file's ``record:=true``, a ``.bag`` read through the
``rosbag`` API; ROS 2: the launcher's ``record:=true``, a rosbag2 folder read through rosbags) while the lab
records it live; the figures from the bag are then compared with the live ones: ``demo``'s step metrics,
and ``step_compare``'s per-step difference of the two traces. (``live_plot --bag`` against a live
``live_plot --png`` of the same run is test/rostest/live_plot_bag.test.)"""
import json
import os
import subprocess
import sys

from conftest import ros1_command

from tutorial_controller.lab import bag_runs, step_compare

HOLD_S = '4'
RTF = '4'
# s: a /control/error (a Vector3: no stamp) is timed by its arrival in ROS time, live and in the bag alike,
# but by two subscribers (the lab's, the recorder's), each a little after the server's send, by how much
# depending on the machine's load: five control periods. A bag read on another time base (wall time, the
# bag's start) or from the wrong topic or field is off by seconds or more.
TIME_TOLERANCE_S = 0.05


def ros1(*command, timeout=300):
    args, env = ros1_command(*command)
    result = subprocess.run(args, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=timeout)
    print(result.stdout[-3000:])
    return result


def load(path):
    with open(path) as stream:
        return json.load(stream)


def assert_same_steps(live, from_bag, time_tolerance=TIME_TOLERANCE_S):
    assert len(live['steps']) == len(from_bag['steps']) > 0
    for a, b in zip(live['steps'], from_bag['steps']):
        assert (a['setpoint'], round(a['start'], 3)) == (b['setpoint'], round(b['start'], 3)), (a, b)
        for name in ('rise_time', 'settling_time'):
            assert (a[name] is None) == (b[name] is None) and abs((a[name] or 0) - (b[name] or 0)) <= time_tolerance, \
                (name, a, b)
        assert abs(a['overshoot_pct'] - b['overshoot_pct']) < 0.5, (a, b)
        assert abs(a['steady_state_error'] - b['steady_state_error']) < 0.005, (a, b)


def test_demo_figures_from_a_ros1_bag_are_the_live_ones(tmp_path):
    runs, live, from_bag = tmp_path / 'runs', tmp_path / 'live', tmp_path / 'bag'
    # at real time: the two subscribers' lag, in sim time, is their wall-clock lag times the rate
    ros1('rosrun', 'tutorial_controller', 'demo', '--rtf', '1', '--hold', '3', '--record', str(runs),
         '--out', str(live), 'pid')
    bag = runs / 'pid.bag'
    assert bag.is_file(), 'no bag recorded'
    ros1('rosrun', 'tutorial_controller', 'demo', '--bag', str(bag), '--out', str(from_bag), 'pid')
    a, b = load(live / 'pid_metrics.json'), load(from_bag / 'pid_metrics.json')
    assert a['source'] == 'live' and b['source'] == 'bag pid.bag'
    # the same messages: the recorder starts before the server, and the launch's stop ends it while the
    # server still sends its last ones (0.1 to 0.2 s of them), which the live recorder hears
    assert a['samples'] > 100 and 0.97 * a['samples'] <= b['samples'] <= a['samples'], (a['samples'], b['samples'])
    assert_same_steps(a, b)
    assert os.path.getsize(from_bag / 'pid.png') > 10000


def test_a_step_trace_from_a_ros1_bag_is_the_live_one(tmp_path):
    bag, live, from_bag = tmp_path / 'pid.bag', tmp_path / 'live.json', tmp_path / 'bag.json'
    ros1('python', '-m', 'tutorial_controller.lab.step_trace', 'tutorial.launch', '--rtf', RTF, '--hold', HOLD_S,
         '--record', str(bag), '--out', str(live))
    assert bag.is_file(), 'no bag recorded'
    ros1('python', '-m', 'tutorial_controller.lab.step_trace', 'tutorial.launch', '--hold', HOLD_S,
         '--bag', str(bag), '--out', str(from_bag))
    a, b = load(live), load(from_bag)
    assert len(a['starts']) == len(b['starts']) == len(step_compare.PID_SETPOINTS)
    # stamped data (the encoder's readings, the server's first feedback of each goal) are the same numbers
    assert b['starts'] == a['starts']
    # the lab listens before the launch starts, the launch file's recorder from its own start on
    first, last = b['encoder'][0][0], b['encoder'][-1][0]   # the recorder starts after and stops before the run
    assert {tuple(r) for r in a['encoder'] if first <= r[0] <= last} <= {tuple(r) for r in b['encoder']}
    rows = step_compare.compare(a, b)
    assert all(row['samples'] > 100 and row['rms_rad'] == 0.0 and row['shift_s'] == 0.0 for row in rows), rows


def test_a_ros2_run_from_its_rosbag2_folder(tmp_path):
    bag, live, from_bag = tmp_path / 'pid_ros2', tmp_path / 'live.json', tmp_path / 'bag.json'
    # at real time: live, a /control/error is dated by its send, from the bag by its receipt; the lag
    # between the two, in sim time, is its wall-clock lag times the rate
    result = subprocess.run([sys.executable, '-m', 'tutorial_controller.lab.ros2_step_trace', 'tutorial', '--rtf', '1',
                             '--hold', '3', '--record', str(bag), '--out', str(live),
                             '--log-dir', str(tmp_path / 'logs')],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=300)
    print(result.stdout[-3000:])
    assert bag_runs.is_rosbag2(str(bag)), 'no rosbag2 folder recorded'
    ros1('python', '-m', 'tutorial_controller.lab.step_trace', 'tutorial.launch', '--hold', '3',
         '--bag', str(bag), '--out', str(from_bag))
    a, b = load(live), load(from_bag)
    assert b['middleware'] == 'ROS 2' and len(a['starts']) == len(b['starts']) == len(step_compare.PID_SETPOINTS)
    # the encoder's readings are stamped: the same numbers; a step's start is the first /control/error of
    # its set-point, live dated by DDS's send time, from the bag by its receipt: within a few ms
    first, last = b['encoder'][0][0], b['encoder'][-1][0]   # the recorder starts after and stops before the run
    assert {tuple(r) for r in a['encoder'] if first <= r[0] <= last} <= {tuple(r) for r in b['encoder']}
    assert all(abs(x - y) <= TIME_TOLERANCE_S for x, y in zip(a['starts'], b['starts'])), (a['starts'], b['starts'])
    rows = step_compare.compare(a, b)
    # the bag times a message by its receipt, the live trace by its send: on a busy machine the two differ by
    # a few ms of a moving servo; the step comparison's own bound
    assert all(row['samples'] > 100 and row['rms_rad'] < step_compare.MATCH_RMS for row in rows), rows

    # demo's figures from the ROS 2 bag are those of the live trace's /control/error
    out = tmp_path / 'demo'
    ros1('rosrun', 'tutorial_controller', 'demo', '--bag', str(bag), '--out', str(out), 'pid')
    from_demo = load(out / 'pid_metrics.json')
    from tutorial_controller.dashboard.step_metrics import split_steps, step_metrics
    from tutorial_controller.lab.servo_experiment import SETTLING_BAND, SETTLING_MIN_BAND
    steps = [step_metrics(times, positions, start, setpoint, SETTLING_BAND, SETTLING_MIN_BAND)
             for setpoint, times, positions, start in split_steps([e[:3] for e in a['errors']])]
    assert_same_steps({'steps': steps}, from_demo)
