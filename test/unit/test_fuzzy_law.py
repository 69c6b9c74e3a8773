"""The chapter's incremental fuzzy law: ce per step, u += out/90, u clamped, bumpless reset."""
import math
import os

import pytest

from tutorial_controller.fuzzy import IncrementalFuzzyLaw, compile_definition, load_definition

SERVO = load_definition(os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'fuzzy', 'servo.yaml'))
CONTROLLER = compile_definition(SERVO)


def test_each_step_adds_out_over_90_with_ce_the_change_of_error():
    law = IncrementalFuzzyLaw(CONTROLLER)
    law.reset(0.2)
    assert law.u == 0.2
    u1 = law.update(1.0, 0.2, 0.01)          # first step of a goal: ce = 0
    assert law.last_change == 0.0
    assert u1 == pytest.approx(0.2 + CONTROLLER.evaluate(0.8, 0.0) / 90.0)
    u2 = law.update(1.0, 0.3, 0.01)          # e 0.8 -> 0.7: ce = -0.1
    assert law.last_change == pytest.approx(-0.1)
    assert u2 == pytest.approx(u1 + CONTROLLER.evaluate(0.7, -0.1) / 90.0)


def test_output_is_clamped_to_plus_minus_pi():
    law = IncrementalFuzzyLaw(CONTROLLER)
    law.reset(3.1)
    for _ in range(200):
        u = law.update(6.0, 0.0, 0.01)
    assert u == pytest.approx(math.pi)
    law.reset(-5.0)                           # a reading beyond the limits starts clamped
    assert law.u == -math.pi
    for _ in range(3):
        assert law.update(-6.0, 0.0, 0.01) == -math.pi


def test_time_that_did_not_advance_changes_nothing():
    law = IncrementalFuzzyLaw(CONTROLLER)
    law.reset(0.0)
    assert law.update(1.0, 0.0, 0.0) == 0.0
    assert law.update(1.0, 0.0, -0.01) == 0.0
    law.update(1.0, 0.0, 0.01)
    assert law.last_change == 0.0 and law.u > 0.0


def test_converges_without_overshoot_on_an_ideal_position_servo():
    law = IncrementalFuzzyLaw(CONTROLLER)
    position = 0.0
    law.reset(position)
    peak = 0.0
    for _ in range(3000):                     # 30 s at 100 Hz; the servo follows its target exactly
        position = law.update(1.0, position, 0.01)
        peak = max(peak, position)
    assert abs(position - 1.0) < 1e-3 and peak <= 1.0 + 1e-9


def test_gain_and_limits_override_the_definition_and_are_checked():
    law = IncrementalFuzzyLaw(CONTROLLER, gain=0.5, limits=(-1.0, 1.0))
    law.reset(0.0)
    assert law.update(3.0, 0.0, 0.01) == pytest.approx(0.5 * CONTROLLER.evaluate(3.0, 0.0))
    with pytest.raises(ValueError):
        IncrementalFuzzyLaw(CONTROLLER, limits=(1.0, -1.0))
    with pytest.raises(ValueError):
        IncrementalFuzzyLaw(CONTROLLER, gain=float('inf'))
