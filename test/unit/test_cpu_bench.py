"""The CPU bench's step-period figures (lab.cpu_bench._periods): what it prints of each server's loop."""
from tutorial_controller.lab.cpu_bench import _periods


def test_periods_of_a_steady_loop_with_one_late_step():
    times = [0.01 * k for k in range(200)]
    times[100] += 0.004   # one step 4 ms late: a 14 ms gap, then a 6 ms one
    figures = _periods(times)
    assert figures['steps'] == 200
    assert abs(figures['median'] - 10.0) < 1e-6
    assert abs(figures['max'] - 14.0) < 1e-6
    assert abs(figures['p99'] - 10.0) < 1e-6   # 1 gap in 199 is under the 99th percentile


def test_periods_need_two_steps():
    assert _periods([]) is None
    assert _periods([1.0]) is None
