"""The IMU low-pass's time steps: from the header stamps, else from the reception times."""
import pytest

from tutorial_controller.air2.filters import LowPass, SampleClock


def test_steps_from_increasing_stamps():
    clock = SampleClock()
    assert clock.step(1.00, 1.05) == 0.0
    assert clock.step(1.01, 1.09) == pytest.approx(0.01)    # the stamps, not the jittery reception
    assert clock.step(1.02, 1.10) == pytest.approx(0.01)


def test_zero_stamps_use_the_reception_time():
    clock = SampleClock()
    clock.step(0.0, 2.00)
    assert clock.step(0.0, 2.01) == pytest.approx(0.01)
    assert clock.step(0.0, 2.03) == pytest.approx(0.02)


def test_a_repeated_or_older_stamp_uses_the_reception_time_and_counts_no_step_twice():
    clock = SampleClock()
    clock.step(1.00, 1.00)
    assert clock.step(1.00, 1.01) == pytest.approx(0.01)    # repeated stamp
    assert clock.step(0.99, 1.02) == pytest.approx(0.01)    # older stamp
    assert clock.step(1.03, 1.03) == pytest.approx(0.01)    # trusted again only after a trusted one
    assert clock.step(1.04, 1.05) == pytest.approx(0.01)


def test_reception_time_going_back_is_a_jump():
    clock = SampleClock()
    clock.step(5.0, 5.0)
    assert clock.step(0.1, 0.1) is None
    assert clock.step(0.11, 0.12) == pytest.approx(0.01)    # the new clock goes on from there


def test_a_zero_stamp_no_longer_freezes_the_filter():
    clock, low_pass = SampleClock(), LowPass(0.5)
    low_pass.update(0.0, clock.step(0.0, 1.0))
    for i in range(1, 101):
        value = low_pass.update(1.0, clock.step(0.0, 1.0 + 0.01 * i))
    assert value == pytest.approx(1.0 - 2.718281828 ** -2, abs=1e-3)   # 1 s through a 0.5 s filter
