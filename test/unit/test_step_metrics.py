"""Step-response figures on responses whose figures are known in closed form."""
import math

import pytest

from tutorial_controller.dashboard.step_metrics import format_table, split_steps, step_metrics

DT = 0.001


def first_order(tau, start, setpoint, duration):
    times = [i * DT for i in range(int(duration / DT) + 1)]
    return times, [setpoint + (start - setpoint) * math.exp(-t / tau) for t in times]


def test_first_order_step():
    times, positions = first_order(0.5, 0.0, 2.0, 6.0)
    m = step_metrics(times, positions, 0.0, 2.0, band=0.02, min_band=0.0)
    assert m['rise_time'] == pytest.approx(0.5 * math.log(9), abs=2 * DT)   # 10-90 % of a first order
    assert m['overshoot_pct'] == 0.0
    assert m['settling_time'] == pytest.approx(0.5 * math.log(50), abs=2 * DT)   # 2 % band
    assert m['steady_state_error'] == pytest.approx(0.0, abs=1e-3)


def test_negative_step_and_overshoot():
    # Underdamped second order, zeta 0.5: overshoot exp(-pi*zeta/sqrt(1-zeta^2)) = 16.3 %
    zeta, wn = 0.5, 4.0
    wd = wn * math.sqrt(1 - zeta ** 2)
    times = [i * DT for i in range(int(8 / DT))]
    unit = [1 - math.exp(-zeta * wn * t) * (math.cos(wd * t) + zeta / math.sqrt(1 - zeta ** 2) * math.sin(wd * t))
            for t in times]
    positions = [1.0 - 3.0 * u for u in unit]   # from 1 to -2
    m = step_metrics(times, positions, 1.0, -2.0)
    assert m['overshoot_pct'] == pytest.approx(100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta ** 2)), abs=0.05)
    assert m['rise_time'] > 0 and m['settling_time'] > m['rise_time']


def test_response_that_never_arrives():
    times, positions = first_order(0.5, 0.0, 0.7, 6.0)
    m = step_metrics(times, positions, 0.0, 1.0)   # a 30 % steady-state error
    assert m['rise_time'] is None and m['settling_time'] is None
    assert m['steady_state_error'] == pytest.approx(0.3, abs=1e-3)


def test_split_steps_and_table():
    samples = [(0.0, 1.0, 0.0), (0.1, 1.0, 0.5), (0.2, -1.0, 0.9), (0.3, -1.0, 0.0)]
    steps = split_steps(samples)
    assert [(s[0], s[3], s[1]) for s in steps] == [(1.0, 0.0, [0.0, 0.1]), (-1.0, 0.9, [0.2, 0.3])]
    text = format_table([step_metrics(s[1], s[2], s[3], s[0]) for s in steps])
    assert len(text.splitlines()) == 3 and 'overshoot' in text


def test_mismatched_input():
    with pytest.raises(ValueError):
        step_metrics([0.0, 1.0], [0.0], 0.0, 1.0)
