"""params.py: conversion, checks and clear errors, and the servo simulator's own specs."""
import math

import pytest

from tutorial_controller import params as P
from tutorial_controller.servo.simulation import PARAMS as SIM_PARAMS


def test_missing_names_take_their_default_and_values_are_converted():
    specs = [P.Param('rate', 100.0), P.Param('name', 'servo_joint', str), P.Param('n', 3, int),
             P.Param('gui', False, bool)]
    assert P.validate(specs, {}) == {'rate': 100.0, 'name': 'servo_joint', 'n': 3, 'gui': False}
    got = P.validate(specs, {'rate': 50, 'n': '7', 'gui': True})
    assert got['rate'] == 50.0 and isinstance(got['rate'], float)
    assert got['n'] == 7 and got['gui'] is True


@pytest.mark.parametrize('value', ['fast', None, [1.0], True])
def test_a_float_that_is_not_a_number_is_an_error_naming_the_param(value):
    with pytest.raises(P.ParamError, match='~rate: expected float'):
        P.validate([P.Param('rate', 1.0)], {'rate': value})


@pytest.mark.parametrize('value', [math.nan, math.inf, -math.inf, 'nan'])
def test_non_finite_floats_are_refused(value):
    with pytest.raises(P.ParamError, match='finite'):
        P.validate([P.Param('rate', 1.0)], {'rate': value})


def test_bool_params_refuse_strings():
    # 'false' would be truthy: a launch file quoting a bool badly must not silently mean True
    with pytest.raises(P.ParamError, match='~gui: expected bool'):
        P.validate([P.Param('gui', False, bool)], {'gui': 'false'})


def test_checks():
    assert P.positive(1e-9) is None and P.positive(0) and P.positive(-1)
    assert P.non_negative(0) is None and P.non_negative(-1e-9)
    mode = P.one_of('position', 'velocity')
    assert mode('velocity') is None and 'position, velocity' in mode('torque')
    assert P.ordered_pair([-1, 1]) is None
    for bad in ([1, -1], [0, 0], [0], 'ab', None, [0, math.inf]):
        assert P.ordered_pair(bad)


def test_a_failed_check_names_the_param_and_the_value():
    spec = P.Param('rate', 100.0, float, P.positive)
    with pytest.raises(P.ParamError, match=r"~rate = -5: must be > 0"):
        P.validate([spec], {'rate': -5})


def test_servo_sim_defaults_are_valid_and_as_documented():
    cfg = P.validate(SIM_PARAMS, {})
    assert cfg['command_mode'] == 'velocity'
    assert cfg['physics_rate'] == 1000.0 and cfg['encoder_rate'] == 100.0 and cfg['clock_rate'] == 1000.0
    assert cfg['encoder_delay'] == 0.0 and cfg['encoder_noise'] == 0.0
    assert cfg['joint_name'] == 'servo_joint' and cfg['start_time'] == 0.0 and cfg['gui'] is False


@pytest.mark.parametrize('name, value', [('command_mode', 'torque'), ('physics_rate', 0), ('encoder_rate', -1),
                                         ('encoder_delay', -0.01), ('encoder_noise', -1), ('clock_rate', 0),
                                         ('start_time', -1), ('gui', 'yes'), ('seed', 'abc'),
                                         ('real_time_factor', math.nan)])
def test_servo_sim_refuses_nonsense(name, value):
    with pytest.raises(P.ParamError, match='~' + name):
        P.validate(SIM_PARAMS, {name: value})


def test_bounds_are_the_closed_range_a_check_states():
    assert P.Param('rate', 1.0, float, P.positive).bounds == (0, math.inf)     # 0 itself still fails the check
    assert P.Param('gain', 1.0, float, P.non_negative).bounds == (0, math.inf)
    assert P.Param('priority', 0, int, P.within(0, 99)).bounds == (0, 99)
    assert P.Param('mode', 'a', str, P.one_of('a', 'b')).bounds is None
    assert P.Param('mode', 'a', str, P.one_of('a', 'b')).check.choices == ('a', 'b')
