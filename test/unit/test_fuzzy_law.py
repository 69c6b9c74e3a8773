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


HOLDING = '''Engine: holding
InputVariable: e
  enabled: true
  range: -1.0 1.0
  lock-range: false
  term: P Ramp 0.0 1.0
InputVariable: ce
  enabled: true
  range: -1.0 1.0
  lock-range: false
  term: Z Triangle -1.0 0.0 1.0
OutputVariable: out
  enabled: true
  range: 0.0 1.0
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: 0.0
  lock-previous: true
  term: up Triangle 0.0 1.0 1.0
RuleBlock: rules
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if e is P then out is up
'''


def test_a_new_goal_starts_from_the_measurement_not_the_accumulated_output():
    law = IncrementalFuzzyLaw(CONTROLLER)
    law.reset(0.0)
    for _ in range(50):                       # goal 1: u climbs towards 1.0
        law.update(1.0, 0.0, 0.01)
    assert law.u > 0.1
    law.reset(-0.4)                           # goal 2 from where the servo is: the accumulated u is dropped
    assert law.u == -0.4 and law.previous_error is None
    u = law.update(-0.4, -0.4, 0.01)          # e = 0, ce = 0 on the first step: nothing to add
    assert law.last_change == 0.0 and u == pytest.approx(-0.4 + CONTROLLER.evaluate(0.0, 0.0) / 90.0)


def test_the_change_of_error_is_kept_within_a_goal_and_forgotten_between_goals():
    law = IncrementalFuzzyLaw(CONTROLLER)
    law.reset(0.0)
    law.update(1.0, 0.0, 0.01)
    law.update(1.0, 0.5, 0.01)                # within the goal: ce = 0.5 - 1.0
    assert law.last_change == pytest.approx(-0.5)
    law.reset(0.5)
    law.update(3.0, 0.5, 0.01)                # a new goal's first step: ce = 0, not 2.5 - 0.5
    assert law.last_change == 0.0


def test_a_general_engines_previous_output_is_kept_within_a_goal_and_reset_between_goals():
    from tutorial_controller.fuzzy import read_fll
    definition = read_fll(HOLDING)
    controller = compile_definition(definition)
    assert controller.stateful                 # lock-previous: the general engine, one per law
    law, other = IncrementalFuzzyLaw(controller), IncrementalFuzzyLaw(controller)
    assert law.controller is not other.controller and law.controller is not controller
    law.reset(0.0)
    law.update(0.5, 0.0, 0.01)                 # e = 0.5 fires "up"
    fired = law.last_output
    assert fired > 0.0
    law.update(-0.5, 0.0, 0.01)                # e < 0 fires nothing: lock-previous holds the last output
    assert law.last_output == fired
    other.reset(0.0)
    other.update(-0.5, 0.0, 0.01)              # another law's engine has no previous output: the default
    assert other.last_output == 0.0
    law.reset(0.0)                             # a new goal: the previous output belongs to the last one
    law.update(-0.5, 0.0, 0.01)
    assert law.last_output == 0.0
