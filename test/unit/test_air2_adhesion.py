"""The magnetic adhesion law and its sizing rule."""
import pytest

from tutorial_controller.air2.adhesion import MagneticAdhesion, holding_margin, minimum_peak_force

LAW = MagneticAdhesion(peak_force=150.0, characteristic_gap=0.005, max_gap=0.03)


def test_full_force_in_contact_and_half_at_the_characteristic_gap():
    assert LAW.force(0.0) == 150.0
    assert LAW.force(-0.001) == 150.0          # penetration is contact
    assert LAW.force(0.005) == pytest.approx(75.0)
    assert LAW.force(0.010) == pytest.approx(150.0 / 9.0)


def test_force_falls_monotonically_and_is_zero_beyond_the_max_gap():
    gaps = [i * 0.001 for i in range(31)]
    forces = [LAW.force(g) for g in gaps]
    assert all(a > b for a, b in zip(forces, forces[1:]))
    assert LAW.force(0.0301) == 0.0
    assert LAW.force(1.0) == 0.0


def test_sizing_rule_for_the_chosen_values():
    # 10 kg, mu 0.5: friction must hold 2 m g = 196 N, so F0 >= 98.1 N per wheel; 150 N gives ~3 weights.
    assert minimum_peak_force(10.0, 9.81, 0.5) == pytest.approx(98.1)
    assert holding_margin(150.0, 10.0, 9.81, 0.5) == pytest.approx(3.058, abs=1e-3)
    assert holding_margin(minimum_peak_force(10.0, 9.81, 0.5), 10.0, 9.81, 0.5) == pytest.approx(2.0)


def test_nonsense_parameters_are_refused():
    with pytest.raises(ValueError):
        MagneticAdhesion(150.0, 0.0, 0.03)
    with pytest.raises(ValueError):
        MagneticAdhesion(-1.0, 0.005, 0.03)
