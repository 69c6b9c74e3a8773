"""SimClock (exact time, pacing) and Schedule (periodic outputs), with a fake wall clock."""
import math
import time

import pytest

from tutorial_controller.sim.clock import Schedule, SimClock, to_ns


class FakeWall(object):
    """A wall clock that moves only when slept on, or when the test says the work took time."""

    def __init__(self):
        self.t = 100.0
        self.slept = []

    def __call__(self):
        return self.t

    def sleep(self, dt):
        self.slept.append(dt)
        self.t += dt


def test_time_is_exact_integer_nanoseconds_with_no_drift():
    clock = SimClock(1e-3, real_time_factor=0)
    assert clock.step_ns == 1000000 and clock.now_ns == 0 and clock.step_index == 0
    for _ in range(1000000):
        clock.tick()
    assert clock.now_ns == 1000 * 10 ** 9          # float accumulation of 1e-3 would be off by ~1e-7 s
    assert isinstance(clock.now_ns, int)
    assert clock.now_s == 1000.0


def test_odd_steps_round_once_and_start_time_offsets():
    clock = SimClock(1.0 / 3, real_time_factor=0, start_ns=to_ns(2.5))
    assert clock.step_ns == 333333333
    for _ in range(3):
        clock.tick()
    assert clock.now_ns == 2500000000 + 999999999
    clock.reset(0)
    assert clock.now_ns == 0 and clock.step_index == 0


@pytest.mark.parametrize('rtf', [0.0, -1.0, math.inf])
def test_no_pacing_when_as_fast_as_possible(rtf):
    wall = FakeWall()
    clock = SimClock(1e-3, real_time_factor=rtf, wall=wall, sleep=wall.sleep)
    assert not clock.pacing
    for _ in range(100):
        clock.tick()
    assert wall.slept == []


@pytest.mark.parametrize('rtf', [1.0, 4.0, 0.5])
def test_pacing_holds_the_real_time_factor(rtf):
    wall = FakeWall()
    clock = SimClock(1e-3, real_time_factor=rtf, wall=wall, sleep=wall.sleep)
    start = wall.t
    for _ in range(1000):
        wall.t += 1e-5                      # the step's work: well within budget
        clock.tick()
    assert wall.t - start == pytest.approx(1.0 / rtf, rel=1e-9)
    assert clock.measured_rtf() == pytest.approx(rtf, rel=1e-9)
    assert clock.overruns == 0


def test_pacing_catches_up_small_lags_without_sleeping():
    wall = FakeWall()
    clock = SimClock(1e-3, real_time_factor=1.0, wall=wall, sleep=wall.sleep)
    wall.t += 0.05                         # one slow step (50 ms, under max_lag_s)
    clock.tick()
    for _ in range(49):
        clock.tick()                       # these run unpaced to make the lag up
    assert wall.slept == []
    clock.tick()
    assert sum(wall.slept) == pytest.approx(1e-3)
    assert clock.overruns == 0


def test_a_large_lag_is_dropped_not_raced():
    wall = FakeWall()
    clock = SimClock(1e-3, real_time_factor=1.0, max_lag_s=0.1, wall=wall, sleep=wall.sleep)
    wall.t += 2.0                          # a 2 s stall (a debugger, a swap storm)
    clock.tick()
    assert clock.overruns == 1
    clock.tick()
    assert wall.slept == [pytest.approx(1e-3)]   # paced again at once, not 2000 steps in a burst


def test_real_pacing_against_the_real_clock():
    clock = SimClock(1e-3, real_time_factor=5.0)
    start = time.monotonic()
    for _ in range(500):
        clock.tick()
    elapsed = time.monotonic() - start
    # 0.5 s simulated at 5x = 0.1 s. Pacing may only be late (the machine's load), never early; the upper
    # bound tells 5x from 1x (0.5 s) with room for a busy machine
    assert 0.1 <= elapsed < 0.35


def test_bad_arguments():
    for step in (0, -1e-3, math.nan, math.inf):
        with pytest.raises(ValueError):
            SimClock(step)
    with pytest.raises(ValueError):
        SimClock(1e-3, real_time_factor=math.nan)
    with pytest.raises(ValueError):
        Schedule(100, 0)
    with pytest.raises(ValueError):
        Schedule(math.nan, 1e-3)


def test_schedule_fires_at_its_own_rate_from_step_zero():
    encoder = Schedule(100, 1e-3)
    assert encoder.period_steps == 10 and encoder.rate_hz == pytest.approx(100)
    due = [k for k in range(50) if encoder.due(k)]
    assert due == [0, 10, 20, 30, 40]


def test_schedules_side_by_side():
    clock_out, encoder = Schedule(1000, 1e-3), Schedule(50, 1e-3)
    steps = range(1, 1001)
    assert sum(clock_out.due(k) for k in steps) == 1000
    assert sum(encoder.due(k) for k in steps) == 50


def test_schedule_rounds_to_the_step_grid_and_says_so():
    odd = Schedule(300, 1e-3)               # 3.33 steps: every 3 steps, 333 Hz
    assert odd.period_steps == 3
    assert odd.rate_hz == pytest.approx(1000.0 / 3)
    assert Schedule(5000, 1e-3).period_steps == 1          # faster than the steps: every step
    never = Schedule(0, 1e-3)
    assert not any(never.due(k) for k in range(100))
