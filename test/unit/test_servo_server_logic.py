"""The servo server's pure decisions and the PID node's parameter validation (no master)."""
import math

import pytest

from tutorial_controller.params import ParamError, validate
from tutorial_controller.ros1.servo.pid_node import NODE_PARAMS
from tutorial_controller.servo.pid_params import check_output_limits, make_law
from tutorial_controller.joint_state import read_joint
from tutorial_controller.servo.control import goal_problem, safe_command
from tutorial_controller.control.settle import SettleCheck

LIMITS = (-math.pi, math.pi)


@pytest.mark.parametrize('setpoint', [float('nan'), float('inf'), -float('inf')])
def test_non_finite_goal_is_refused(setpoint):
    assert 'not a finite number' in goal_problem(setpoint, LIMITS)


def test_goal_limits():
    assert goal_problem(1.0, LIMITS) is None
    assert goal_problem(math.pi, LIMITS) is None
    assert 'outside ~position_limits' in goal_problem(3.2, LIMITS)


def test_read_joint():
    assert read_joint(['a', 'servo_joint'], [0.1, 0.2], 'servo_joint') == (0.2, None)
    for names, positions in ((['other'], [0.1]), ([], []), (['servo_joint'], []),
                             (['servo_joint'], [float('nan')]), (['servo_joint'], [float('inf')])):
        position, reason = read_joint(names, positions, 'servo_joint')
        assert position is None and 'ignored' in reason


def test_safe_command():
    assert safe_command('velocity', 0.7) == 0.0
    assert safe_command('velocity', None) == 0.0
    assert safe_command('position', 0.7) == 0.7
    assert safe_command('position', None) is None
    with pytest.raises(ValueError):
        safe_command('torque', 0.0)


def test_settle_check():
    check = SettleCheck(0.05, 0.5)
    assert not check.settled(0.01, 1.0)
    assert not check.settled(0.01, 1.4)
    assert not check.settled(0.2, 1.45)          # leaves the band: the clock restarts
    assert not check.settled(0.01, 1.5)
    assert check.settled(-0.04, 2.0)
    assert not check.settled(0.01, 0.1)          # time jumped back: restart, no false success


def test_settle_check_disabled_by_zero_tolerance():
    check = SettleCheck(0.0, 0.0)
    assert not any(check.settled(0.0, t) for t in range(10))


def test_rate_bounds_are_inclusive():
    for rate in (1.0, 1000.0):
        assert validate(NODE_PARAMS, {'rate': rate})['rate'] == rate


def test_a_huge_goal_prints_short():
    from tutorial_controller.servo.control import goal_problem
    problem = goal_problem(1e308, (-math.pi, math.pi))
    assert '1e+308' in problem and len(problem) < 100


def test_node_defaults_are_the_chapters():
    settings = check_output_limits(validate(NODE_PARAMS, {}))
    assert (settings['kp'], settings['ki'], settings['kd'], settings['rate']) == (1.5, 0.1, 0.0, 100.0)
    assert (settings['output_min'], settings['output_max']) == (-math.pi, math.pi)
    assert settings['goal_tolerance'] == 0.0 and settings['command_mode'] == 'velocity'
    law = make_law(settings)
    assert (law.kp, law.ki, law.kd, law.anti_windup) == (1.5, 0.1, 0.0, 'clamp')


@pytest.mark.parametrize('raw, words', [
    ({'rate': 0.0}, 'rate'), ({'rate': -5}, 'rate'), ({'rate': 0.001}, 'within [1, 1000]'),
    ({'rate': 5000.0}, 'within [1, 1000]'), ({'liveness_timeout': 0.0}, 'liveness_timeout'),
    ({'kp': -1.0}, 'kp'), ({'ki': 'x'}, 'ki'),
    ({'kd': float('nan')}, 'kd'), ({'anti_windup': 'none'}, 'anti_windup'),
    ({'derivative_on': 'setpoint'}, 'derivative_on'), ({'command_mode': 'torque'}, 'command_mode'),
    ({'position_limits': [1.0, -1.0]}, 'position_limits'), ({'position_limits': 3}, 'position_limits'),
    ({'sensor_timeout': 0.0}, 'sensor_timeout'), ({'goal_tolerance': -0.1}, 'goal_tolerance'),
    ({'joint_name': ''}, 'joint_name'), ({'output_min': 2.0, 'output_max': 1.0}, 'output_min'),
])
def test_nonsense_params_are_refused(raw, words):
    with pytest.raises(ParamError) as error:
        check_output_limits(validate(NODE_PARAMS, raw))
    assert words in str(error.value)
