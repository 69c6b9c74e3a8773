"""ROS 2 params files: the nodes read ``--ros-args --params-file FILE`` (the shipped config/ros2/<scenario>.yaml,
then a user's), AIR-2's gains as nested parameters each with its range; a bad file or a bad value in one
ends the node, or the launcher before any node, with one line naming the file (and the parameter), exit 2."""
import os
import subprocess
import sys

from conftest import ROOT, Node
from tutorial_controller.params import BAD_PARAMETER_EXIT

SHIPPED = os.path.join(ROOT, 'config', 'ros2')
SHELL = [sys.executable, '-m', 'tutorial_controller.ros2.shell.main']


def lines_of(node):
    return [line for line in node.output().splitlines() if line.strip() and not line.startswith('pybullet build time')]


def get(node, name):
    done = subprocess.run(SHELL + ['param', 'get', node, name], capture_output=True, text=True, timeout=60)
    return done.stdout.strip()


def test_air2_gains_are_nested_parameters_from_the_files(nodes, tmp_path):
    mine = tmp_path / 'gains.yaml'
    mine.write_text('/**/air2_server:\n  ros__parameters:\n    gains:\n      orientation: {wheel: 0.005}\n')
    server = nodes('tutorial_controller.ros2.air2.server', namespace='/air2', ros_args=[
        '--params-file', os.path.join(SHIPPED, 'air2.yaml'), '--params-file', str(mine)])
    assert get('/air2/air2_server', 'gains.orientation.wheel') == 'Double value is: 0.005', server.output()
    assert get('/air2/air2_server', 'gains.linear.wheel') == 'Double value is: 0.03'
    assert get('/air2/air2_server', 'max_linear_speed') == 'Double value is: 0.1'
    described = subprocess.run(SHELL + ['param', 'dump', '/air2/air2_server'], capture_output=True, text=True,
                               timeout=60).stdout
    assert '    gains:\n      free:\n        steering: 0.03\n        wheel: 0.03\n' in described, described
    assert server.process.poll() is None


def test_a_bad_value_in_a_params_file_names_the_file_and_the_parameter(logs, tmp_path):
    mine = tmp_path / 'air2.yaml'
    mine.write_text('/**/air2_server:\n  ros__parameters:\n    gains: {linear: {wheel: -0.03}}\n')
    node = Node(logs, 'tutorial_controller.ros2.air2.server', namespace='/air2', ros_args=['--params-file', str(mine)])
    assert node.wait(30.0) == BAD_PARAMETER_EXIT, node.output()
    lines = lines_of(node)
    assert len(lines) == 1 and lines[0].endswith(
        'bad parameter: ~gains.linear.wheel = -0.03: must be > 0 (from %s)' % mine), lines


def test_a_params_file_that_is_not_one_is_named_exit_2(logs, tmp_path):
    mine = tmp_path / 'flat.yaml'
    mine.write_text('servo_sim:\n  encoder_rate: 50.0\n')
    node = Node(logs, 'tutorial_controller.ros2.servo.sim_node', ros_args=['--params-file', str(mine)])
    assert node.wait(30.0) == BAD_PARAMETER_EXIT, node.output()
    assert lines_of(node) == ['servo_sim: bad params file: %s: servo_sim: expected "ros__parameters:" and the '
                              'parameters under it' % mine]


def test_the_launcher_refuses_a_bad_params_file_before_any_node(tmp_path):
    mine = tmp_path / 'broken.yaml'
    mine.write_text('/**/TutorialServer:\n  ros__parameters:\n    kp: [1\n')
    done = subprocess.run([sys.executable, '-m', 'tutorial_controller.ros2.launch', 'tutorial',
                           'params_file:=%s' % mine], capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and done.stdout == ''
    assert done.stderr.startswith('launch: %s: not YAML: ' % mine) and len(done.stderr.splitlines()) == 1, done.stderr
