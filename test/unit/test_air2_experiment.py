"""The pure parts around the AIR-2 server: the experiment's evaluation (what the table and the targets
say), the server's success measure and gains check, the client's Twist check."""
import math

import pytest
from geometry_msgs.msg import Twist

from tutorial_controller.lab import air2_experiment as experiment
from tutorial_controller.air2.goal_control import twist_problem
from tutorial_controller.air2.goal_control import relative_error
from tutorial_controller.air2.server_settings import _is_gains

R, WHEEL = 7.5, 0.05
AXES = experiment.AXES
ON_TANK = (R + WHEEL - 0.002, 0.0, 0.0)


def recording(goal, obtained, start=0.0, end=10.0, lag=1.0, dt=0.02):
    """Ground truth that sits at 0 for ``lag`` s and then at ``obtained``."""
    samples = []
    for n in range(int(round((end - start) / dt))):
        t = start + n * dt
        samples.append((t, obtained if t >= start + lag else (0.0, 0.0, 0.0), ON_TANK))
    return samples


def feedback_for(index, mode, start=0.0, steer_until=0.5, end=10.0):
    return [(start + k * 0.05, index, mode, 'steering' if k * 0.05 < steer_until else 'driving')
            for k in range(int((end - start) / 0.05))]


def test_chapter_setpoints():
    labels = [(label, mode) for label, _, mode in experiment.chapter_setpoints(0.05, 0.1)]
    assert labels == [('x_dot', 'linear'), ('y_dot', 'linear'), ('x_dot + y_dot', 'linear'),
                      ('x_dot + theta_dot', 'free'), ('theta_dot', 'orientation')]
    diagonal = experiment.chapter_setpoints(0.05, 0.1)[2][1]
    assert math.hypot(diagonal[0], diagonal[1]) == pytest.approx(0.05)


def test_a_settled_setpoint_meets_the_targets():
    goal = (0.05, 0.0, 0.1)
    rows = experiment.evaluate([('free', goal, 'free', 0.0, 10.0, None)], recording(goal, (0.0495, 0.0, 0.1012)),
                               feedback_for(0, 'free'), 3.0, WHEEL, R, 0.01)
    row = rows[0]
    assert row['ok'] and row['mode_ok'] and row['attached']
    assert sorted(row['axes']) == ['theta_dot', 'x_dot']
    assert row['axes']['x_dot']['ss_error_pct'] == pytest.approx(1.0)
    assert row['axes']['theta_dot']['ss_error_pct'] == pytest.approx(1.2)
    assert row['reorienting_time'] == pytest.approx(0.5)
    assert row['max_gap'] == pytest.approx(-0.002)
    # re-oriented, so the step is measured from standstill
    assert row['axes']['x_dot']['start'] == 0.0
    assert 'free' in experiment.format_rows(rows)


@pytest.mark.parametrize('obtained, feedback_mode, position, ended, failing', [
    ((0.047, 0.0, 0.0), 'linear', ON_TANK, None, 'ss'),          # 6 % short
    ((0.05, 0.0, 0.0), 'free', ON_TANK, None, 'mode'),            # the switcher chose wrong
    ((0.05, 0.0, 0.0), 'linear', (R + 0.08, 0.0, 0.0), None, 'gap'),   # 3 cm off the tank
    ((0.05, 0.0, 0.0), 'linear', ON_TANK, 'ABORTED: odom silent', 'ended'),
])
def test_each_target_can_fail(obtained, feedback_mode, position, ended, failing):
    goal = (0.05, 0.0, 0.0)
    truth = [(t, xi, position) for t, xi, _ in recording(goal, obtained)]
    row = experiment.evaluate([('x', goal, 'linear', 0.0, 10.0, ended)], truth, feedback_for(0, feedback_mode),
                              3.0, WHEEL, R, 0.01)[0]
    assert not row['ok']
    assert row['mode_ok'] == (failing != 'mode')
    assert row['attached'] == (failing != 'gap')
    assert row['axes']['x_dot']['ss_ok'] == (failing != 'ss')
    if ended:
        assert 'ended early: ABORTED' in experiment.format_rows([row])


@pytest.mark.parametrize('obtained, axis', [
    ((0.05, 0.003, 0.0), 'y_dot'),      # drifts sideways at 6 % of the speed
    ((0.05, 0.0, -0.006), 'theta_dot'),  # spins
])
def test_uncommanded_components_are_bounded(obtained, axis):
    goal = (0.05, 0.0, 0.0)
    row = experiment.evaluate([('x', goal, 'linear', 0.0, 10.0, None)], recording(goal, obtained),
                              feedback_for(0, 'linear'), 3.0, WHEEL, R, 0.01)[0]
    assert row['axes']['x_dot']['ss_ok'] and row['mode_ok'] and row['attached']
    assert not row['ok']
    assert sorted(row['uncommanded']) == ['theta_dot', 'y_dot']
    assert not row['uncommanded'][axis]['ok']
    assert row['uncommanded'][axis]['mean'] == pytest.approx(obtained[AXES.index(axis)])
    assert 'NO' in experiment.format_rows([row])
    within = tuple(0.8 * v if i else v for i, v in enumerate(obtained))   # 80 % of the limit breach: 0.0024, 0.0048
    row = experiment.evaluate([('x', goal, 'linear', 0.0, 10.0, None)], recording(goal, within),
                              feedback_for(0, 'linear'), 3.0, WHEEL, R, 0.01)[0]
    assert row['ok'], row['uncommanded']


def test_feedback_is_filed_by_goal_not_by_time():
    goal = (0.05, 0.0, 0.0)
    late_from_previous = [(0.01, 0, 'orientation', 'driving')]   # arrives after the new set-point began
    rows = experiment.evaluate([('a', (0.0, 0.0, 0.1), 'orientation', -10.0, 0.0, None),
                                ('b', goal, 'linear', 0.0, 10.0, None)],
                               recording(goal, goal, start=-10.0), late_from_previous + feedback_for(1, 'linear'),
                               3.0, WHEEL, R, 0.01)
    assert rows[1]['modes'] == ['linear']


def test_relative_error_counts_only_commanded_components():
    scales = (0.002, 0.002, 0.005)
    assert relative_error((0.05, 0.0, 0.0), (0.049, 0.001, 0.3), scales) == pytest.approx(0.02)
    assert relative_error((0.0, 0.0, 0.1), (0.01, 0.0, 0.095), scales) == pytest.approx(0.05)
    assert relative_error((0.0, 0.0, 0.0), (0.01, 0.01, 0.01), scales) == 0.0


@pytest.mark.parametrize('gains, ok', [
    ({}, True), ({'linear': {'wheel': 0.03}}, True), ({'free': {'wheel': 0.02, 'steering': 0.04}}, True),
    ({'sideways': {'wheel': 0.03}}, False), ({'linear': {'wheel': -1.0}}, False),
    ({'linear': {'speed': 0.03}}, False), ({'linear': {'wheel': float('nan')}}, False), ([0.03], False),
    ({'linear': {'wheel': True}}, False),
])
def test_gains_check(gains, ok):
    assert (_is_gains(gains) is None) == ok


def twist(**values):
    msg = Twist()
    for name, value in values.items():
        part, axis = name.split('_')
        setattr(getattr(msg, part), axis, value)
    return msg


def test_twist_check():
    assert twist_problem(twist(linear_x=0.05, linear_y=-0.02, angular_z=0.1)) is None
    assert 'not finite' in twist_problem(twist(linear_x=float('nan')))
    assert 'not finite' in twist_problem(twist(angular_z=float('inf')))
    assert 'tangent plane' in twist_problem(twist(linear_z=0.01))
    assert 'tangent plane' in twist_problem(twist(angular_x=0.1))


def test_overshoot_ignores_the_previous_speed_while_the_wheels_stop():
    goal = (0.0354, 0.0354, 0.0)
    truth = [(t, (0.0, 0.05, 0.0) if t < 0.3 else (0.0, 0.0, 0.0) if t < 1.0 else goal, ON_TANK)
             for t in [n * 0.02 for n in range(500)]]        # y_dot 0.05 lingers 0.3 s, stopped, then driving
    row = experiment.evaluate([('diag', goal, 'linear', 0.0, 10.0, None)], truth,
                              feedback_for(0, 'linear', steer_until=1.0), 3.0, WHEEL, R, 0.01)[0]
    assert row['axes']['y_dot']['overshoot_pct'] == pytest.approx(0.0)
    assert row['axes']['y_dot']['settling_time'] == pytest.approx(1.0)
    assert row['reorienting_time'] == pytest.approx(1.0)
