"""What the dashboard's page may send (pure): checked with the servers' own rules, a clear message and
nothing sent for anything else."""
import math

import pytest

from tutorial_controller.air2.switcher import Switcher
from tutorial_controller.dashboard import validation as v

LIMITS = (-math.pi, math.pi)
SWITCHER = Switcher(0.002, 0.005, 0.1, 0.2)   # config/air2_control.yaml


@pytest.mark.parametrize('text,value', [('1.0', 1.0), (' -0.5 ', -0.5), ('3', 3.0), (2, 2.0), ('1e-3', 0.001)])
def test_setpoint_accepts_numbers_within_the_limits(text, value):
    assert v.setpoint(text, LIMITS) == value


@pytest.mark.parametrize('text,says', [
    ('abc', "set-point: 'abc' is not a number"), ('', 'empty'), ('   ', 'empty'), ('nan', 'not a finite number'),
    ('inf', 'not a finite number'), ('-Infinity', 'not a finite number'), ('10', 'outside ~position_limits'),
    (None, 'not a number'), (True, 'not a number'), ([1], 'not a number'), ('1,5', 'not a number')])
def test_setpoint_refuses_with_a_message(text, says):
    with pytest.raises(v.InputError) as error:
        v.setpoint(text, LIMITS)
    assert says in str(error.value)


def test_gain_within_the_range_the_server_describes():
    ranges = {'kp': (0.0, 100.0), 'ki': (0.0, 100.0), 'kd': (0.0, 100.0)}
    assert v.gain('kp', '2.25', ranges) == ('kp', 2.25)
    assert v.gain('kd', 0, ranges) == ('kd', 0.0)
    for name, value, says in (('kp', '-1', 'outside the server'), ('ki', '100.5', 'outside the server'),
                              ('kp', 'abc', "kp: 'abc' is not a number"), ('kp', 'nan', 'not a finite'),
                              ('rate', '1', "unknown gain 'rate'"), ('/use_sim_time', '1', 'unknown gain')):
        with pytest.raises(v.InputError) as error:
            v.gain(name, value, ranges)
        assert says in str(error.value)
    with pytest.raises(v.InputError) as error:
        v.gain('kp', '1', {})
    assert 'none' in str(error.value)


def test_cmd_vel_within_the_servers_speed_limits():
    assert v.cmd_vel('0.05', '0', '0', SWITCHER) == (0.05, 0.0, 0.0)
    assert v.cmd_vel('0.07', '-0.07', '0.2', SWITCHER) == (0.07, -0.07, 0.2)
    for args, says in ((('0.5', '0', '0'), 'exceeds max_linear_speed'), (('0.08', '0.08', '0'), 'exceeds max_linear_speed'),
                       (('0', '0', '-0.3'), 'exceeds max_angular_speed'), (('fast', '0', '0'), "x_dot: 'fast'"),
                       (('0', 'nan', '0'), 'y_dot'), (('0', '0', ''), 'theta_dot: empty')):
        with pytest.raises(v.InputError) as error:
            v.cmd_vel(*args, SWITCHER)
        assert says in str(error.value)


def test_rate_limit_turns_a_flood_into_a_message():
    now = [0.0]
    limit = v.RateLimit(count=5, period=1.0, clock=lambda: now[0])
    for _ in range(5):
        limit.check('goal')
        now[0] += 0.01
    with pytest.raises(v.InputError) as error:
        limit.check('goal')
    assert 'at most 5 a second' in str(error.value)
    now[0] += 1.0
    limit.check('goal')   # a second later it goes again

