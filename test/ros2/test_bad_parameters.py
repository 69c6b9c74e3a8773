"""A parameter a node cannot run with ends it with one FATAL line naming the parameter and exit status 2,
as on ROS 1 (nothing else is said but PyBullet's own banner, printed as it loads)."""
import pytest

from conftest import Node
from tutorial_controller.params import BAD_PARAMETER_EXIT

CASES = [
    ('tutorial_controller.ros2.servo.sim_node', [('command_mode', 'sideways')],
     "~command_mode = 'sideways': must be one of position, velocity"),
    ('tutorial_controller.ros2.servo.sim_node', [('encoder_rate', '0.0')], '~encoder_rate = 0.0: must be > 0'),
    ('tutorial_controller.ros2.servo.sim_node', [('physics_rate', 'fast')], "~physics_rate: expected float, got 'fast'"),
    ('tutorial_controller.ros2.servo.sim_node', [('realtime_priority', '100')],
     '~realtime_priority = 100: must be within [0, 99]'),
    ('tutorial_controller.ros2.air2.sim_node', [('start_latitude', '100.0')],
     '~start_latitude = 100.0: must be within [-80, 80]'),
    ('tutorial_controller.ros2.air2.odometry_node', [('max_gap', '-1.0')], '~max_gap = -1.0: must be > 0'),
    ('tutorial_controller.ros2.servo.server pid', [('kp', '-1.0')], '~kp = -1.0: must be within [0, 100]'),
    ('tutorial_controller.ros2.servo.server pid', [('output_min', '1.0'), ('output_max', '-1.0')],
     '~output_min (1.0) must be < ~output_max (-1.0)'),
    ('tutorial_controller.ros2.servo.server fuzzy', [('out_of_range', 'wrap')],
     "~out_of_range = 'wrap': must be one of zero, clamp"),
    ('tutorial_controller.ros2.air2.server', [('max_linear_speed', '0.0')], '~max_linear_speed = 0.0: must be > 0'),
    ('tutorial_controller.ros2.servo.client pid', [('feedback_log_period', '-1.0')],
     '~feedback_log_period = -1.0: must be >= 0'),
]


@pytest.mark.parametrize('module, params, message', CASES, ids=[c[2].split(':')[0].split(' ')[0] for c in CASES])
def test_one_fatal_line_and_exit_2(logs, module, params, message):
    module, *args = module.split()
    node = Node(logs, module, params, args=args)
    status = node.wait(30.0)
    lines = [line for line in node.output().splitlines() if line.strip() and not line.startswith('pybullet build time')]
    node.stop()
    assert status == BAD_PARAMETER_EXIT, (status, lines)
    assert len(lines) == 1 and '[FATAL]' in lines[0] and lines[0].endswith('bad parameter: ' + message), lines
