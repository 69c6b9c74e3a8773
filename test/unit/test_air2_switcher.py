"""The switcher (MUX) of Fig. 21: every goal gets the right motion mode, bad goals a reason."""
import math

import pytest

from tutorial_controller.air2.switcher import (FREE, LINEAR, ORIENTATION, STOP, GoalError, Switcher)


@pytest.fixture
def switcher():
    return Switcher(linear_threshold=0.002, angular_threshold=0.005, max_linear_speed=0.1, max_angular_speed=0.2)


@pytest.mark.parametrize('goal, mode', [
    ((0.05, 0.0, 0.0), LINEAR),          # the chapter's first set-point: x_dot
    ((0.0, 0.05, 0.0), LINEAR),          # second: y_dot
    ((0.035, 0.035, 0.0), LINEAR),       # third: x_dot + y_dot
    ((0.05, 0.0, 0.1), FREE),            # fourth: x_dot with theta_dot
    ((0.0, 0.0, 0.1), ORIENTATION),      # fifth: theta_dot alone
    ((0.0, 0.0, -0.1), ORIENTATION),
    ((-0.05, 0.0, -0.1), FREE),
    ((0.0, -0.05, 0.0), LINEAR),
    ((0.0, 0.0, 0.0), STOP),
    ((0.001, -0.001, 0.004), STOP),      # below both thresholds: noise, not a command
    ((0.001, 0.0, 0.1), ORIENTATION),    # a linear speed below its threshold does not make it free
    ((0.05, 0.0, 0.004), LINEAR),        # likewise a theta_dot below its threshold
])
def test_modes(switcher, goal, mode):
    assert switcher.select(*goal) == mode


def test_thresholds_are_on_the_linear_speed_not_each_axis(switcher):
    # each axis 0.0015 < 0.002 but the speed 0.0021 > 0.002
    assert switcher.select(0.0015, 0.0015, 0.0) == LINEAR


@pytest.mark.parametrize('goal, words', [
    ((float('nan'), 0.0, 0.0), 'not finite'),
    ((0.0, float('inf'), 0.0), 'not finite'),
    ((0.0, 0.0, -float('inf')), 'not finite'),
    ((0.08, 0.08, 0.0), 'max_linear_speed'),
    ((0.0, 0.0, 0.3), 'max_angular_speed'),
    ((0.0, 0.0, -0.3), 'max_angular_speed'),
])
def test_bad_goals_raise_with_a_reason(switcher, goal, words):
    with pytest.raises(GoalError) as raised:
        switcher.select(*goal)
    assert words in str(raised.value)


def test_limits_are_inclusive(switcher):
    assert switcher.select(0.1, 0.0, 0.0) == LINEAR
    assert switcher.select(0.0, 0.0, 0.2) == ORIENTATION


@pytest.mark.parametrize('args', [
    (0.0, 0.005, 0.1, 0.2), (0.002, -1.0, 0.1, 0.2), (0.002, 0.005, math.nan, 0.2), (0.2, 0.005, 0.1, 0.2),
])
def test_bad_construction(args):
    with pytest.raises(ValueError):
        Switcher(*args)
