"""``tutorial_ros2`` (the stand-in for ``ros2 topic|action|param``) against a running servo simulator and PID
server: each command of the chapter's steps does what its ros2cli twin does, judged on what the probe heard,
what the server did and what the command printed; bad input gets one line and exit status 2."""
import signal
import subprocess
import sys
import threading
import time

import pytest
from std_msgs.msg import Float64

from conftest import ROOT
from servo_rig import ServoRig

SHELL = [sys.executable, '-m', 'tutorial_controller.ros2.shell.main']
TUTORIAL = 'tutorial_controller_interfaces/action/Tutorial'


def shell(*args, timeout=60):
    return subprocess.run(SHELL + list(args), capture_output=True, text=True, timeout=timeout, cwd=ROOT)


class Started(object):
    """A command running in the background, its output read as it comes (``wait_for``)."""

    def __init__(self, *args):
        self.process = subprocess.Popen(SHELL + list(args), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                        text=True, cwd=ROOT)
        self.lines = []
        self._reader = threading.Thread(target=lambda: self.lines.extend(iter(self.process.stdout.readline, '')),
                                        daemon=True)
        self._reader.start()

    def wait_for(self, text, timeout):
        deadline = time.monotonic() + timeout
        while not any(text in line for line in list(self.lines)):
            assert time.monotonic() < deadline and self.process.poll() is None, ''.join(self.lines)
            time.sleep(0.05)

    def output(self, timeout):
        self.process.wait(timeout)
        self._reader.join(timeout)
        return ''.join(self.lines)


@pytest.mark.parametrize('args, message', [
    (('topic', 'pub', '--once', '/cmd_pos', 'std_msgs/msg/Float64', '{dta: 1.0}'),
     "std_msgs/msg/Float64 has no field 'dta' (it has: data)"),
    (('topic', 'pub', '--once', '/cmd_pos', 'std_msgs/msg/Float64', '{data: one}'),
     "std_msgs/msg/Float64.data: expected a number, got 'one'"),
    (('topic', 'pub', '--once', '/cmd_pos', 'std_msgs/msg/Float64', '{data: [1'), 'not YAML: '),
    (('topic', 'pub', '--once', '/air2/cmd_vel', 'geometry_msgs/Twist', '{linear: {x: true}}'),
     'geometry_msgs/msg/Twist.linear.x: expected a number, got True'),
    (('topic', 'pub', '--once', '/sensor/encoder/servo', 'sensor_msgs/msg/JointState', '{name: servo_joint}'),
     "sensor_msgs/msg/JointState.name: expected a list, got 'servo_joint'"),
    (('topic', 'pub', '--once', '/cmd_pos', 'std_msgs/msg/Float46', '{}'), "std_msgs has no msg 'Float46'"),
    (('action', 'send_goal', '/pid_control', TUTORIAL, '{position: 1.0, speed: 2}'),
     "tutorial_controller_interfaces/action/Tutorial_Goal has no field 'speed' (it has: position)"),
])
def test_bad_input_is_one_line_and_exit_2(args, message):
    done = shell(*args)
    assert done.returncode == 2, (done.returncode, done.stdout, done.stderr)
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith('tutorial_ros2: ') and message in lines[0], lines


def test_usage_error_exits_2():
    done = shell('topic', 'publish', '/cmd_pos')
    assert done.returncode == 2 and 'invalid choice' in done.stderr


def start_servo(nodes, probe, server_params=()):
    """The chapter's PID node set without its client: the simulator and TutorialServer, warmed up (a server
    that has its first reading: a goal before it aborts, servo_rig)."""
    return ServoRig(nodes, probe, 'pid', server=server_params).server


@pytest.fixture
def servo(nodes, probe):
    """As the chapter runs it: a goal runs until it is preempted or canceled."""
    return start_servo(nodes, probe)


def test_pub_once_and_at_a_rate(probe):
    heard = probe.listen(Float64, '/cmd_pos')
    done = shell('topic', 'pub', '--once', '/cmd_pos', 'std_msgs/msg/Float64', 'data: 1.25')
    assert done.returncode == 0, done.stderr
    probe.wait_for(lambda: len(heard) == 1, 5, 'the one message')
    assert heard[0][2].data == 1.25
    start = time.monotonic()
    done = shell('topic', 'pub', '-r', '10', '-t', '5', '/cmd_pos', 'std_msgs/msg/Float64', '{data: -0.5}')
    assert done.returncode == 0, done.stderr
    probe.wait_for(lambda: len(heard) == 6, 5, 'five more')
    sent = [s for s, _, m in heard[1:]]
    assert all(m.data == -0.5 for _, _, m in heard[1:])
    gaps = [(b - a) * 1e-9 for a, b in zip(sent, sent[1:])]
    assert 0.3 < sum(gaps) < 0.8, gaps          # four periods of 0.1 s, on the command's clock
    assert time.monotonic() - start < 30
    assert 'publishing #5: data: -0.5' in done.stdout


def test_goal_feedback_and_success(nodes, probe):
    start_servo(nodes, probe, [('goal_tolerance', 0.05), ('settle_time', 0.3)])   # so that a goal succeeds
    done = shell('action', 'send_goal', '-f', '/pid_control', TUTORIAL, '{position: 0.5}', timeout=60)
    assert done.returncode == 0, (done.stdout, done.stderr)
    out = done.stdout
    assert 'Goal accepted with ID: ' in out and 'Feedback:\n  position: ' in out, out
    assert out.rstrip().endswith('Result:\n  ok: true\n\nGoal finished with status: SUCCEEDED'), out


def test_goal_cancel_interrupt_and_rejection(servo):
    # the chapter's goal runs until it is canceled: by `action cancel`, then by Ctrl-C
    for stop in ('cancel', 'interrupt'):
        goal = Started('action', 'send_goal', '/pid_control', TUTORIAL, '{position: 3.0}')
        goal.wait_for('Goal accepted with ID: ', 60)
        time.sleep(1.0)
        assert goal.process.poll() is None      # the goal runs on
        if stop == 'cancel':
            cancel = shell('action', 'cancel', '/pid_control')
            assert cancel.returncode == 0 and ': accepted; goals canceling: ' in cancel.stdout, cancel.stdout
        else:
            goal.process.send_signal(signal.SIGINT)
        out = goal.output(20)
        assert out.rstrip().endswith('Result:\n  ok: false\n\nGoal finished with status: CANCELED'), out
        assert ('Canceling goal...' in out) == (stop == 'interrupt'), out
        assert goal.process.returncode == 0, out
    assert 'canceled' in servo.output()
    # a goal the server refuses
    done = shell('action', 'send_goal', '/pid_control', TUTORIAL, '{position: .nan}')
    assert done.returncode == 1 and 'Goal was rejected.' in done.stdout, done.stdout


def test_params_list_get_set_dump(servo, tmp_path):
    names = shell('param', 'list', '/TutorialServer')
    assert names.returncode == 0 and '  kp\n' in names.stdout and '  rate\n' in names.stdout, names.stdout
    assert shell('param', 'get', '/TutorialServer', 'kp').stdout.strip() == 'Double value is: 1.5'
    set_kp = shell('param', 'set', '/TutorialServer', 'kp', '2')   # an integer, given the parameter's type
    assert set_kp.returncode == 0 and set_kp.stdout.strip() == 'Set parameter successful', set_kp.stdout
    assert shell('param', 'get', '/TutorialServer', 'kp').stdout.strip() == 'Double value is: 2.0'
    refused = shell('param', 'set', '/TutorialServer', 'kp', '-1.0')
    assert refused.returncode == 1 and refused.stdout.startswith('Setting parameter failed: '), refused.stdout
    read_only = shell('param', 'set', '/TutorialServer', 'rate', '50.0')
    assert read_only.returncode == 1 and 'read-only' in read_only.stdout, read_only.stdout
    assert shell('param', 'get', '/TutorialServer', 'kp').stdout.strip() == 'Double value is: 2.0'
    import yaml
    dumped = shell('param', 'dump', '/TutorialServer')
    values = yaml.safe_load(dumped.stdout)['/TutorialServer']['ros__parameters']
    assert values['kp'] == 2.0 and values['rate'] == 100.0 and values['kd'] == 0.0
    assert 'gains kp 2 ki 0.1 kd 0' in servo.output(), servo.output()   # taken live
    missing = shell('param', 'list', '/NoSuchNode', timeout=30)
    assert missing.returncode == 1 and 'node /NoSuchNode not found' in missing.stderr


def test_echo_and_hz(servo):
    echo = shell('topic', 'echo', '--once', '/sensor/encoder/servo')
    assert echo.returncode == 0, echo.stderr
    assert 'name:\n- servo_joint\nposition:\n- ' in echo.stdout and echo.stdout.rstrip().endswith('---'), echo.stdout
    hz = shell('topic', 'hz', '/sensor/encoder/servo', '--duration', '5')
    rates = [float(line.split()[-1]) for line in hz.stdout.splitlines() if line.startswith('average rate: ')]
    assert hz.returncode == 0 and rates, hz.stdout
    # the simulator's encoder_rate, 100 Hz, by DDS's arrival times: the median window's (the first may come before
    # discovery has matched the simulator)
    assert 80.0 < sorted(rates)[len(rates) // 2] < 120.0, hz.stdout
