"""The PID law against hand-computed values of the chapter's equations, and each option."""
import math

import pytest

from tutorial_controller.pid import PidLaw


def test_chapter_defaults():
    law = PidLaw()
    assert (law.kp, law.ki, law.kd) == (1.5, 0.1, 0.0)
    assert (law.output_min, law.output_max) == (-math.pi, math.pi)
    assert law.anti_windup == 'clamp' and law.derivative_on == 'error'


def test_hand_computed_steps():
    # Small errors, so no step saturates at +-pi: every term of u = kp*e + ki*errSum + kd*dErr counts.
    law = PidLaw(kp=1.5, ki=2.0, kd=0.2)
    law.reset(0.0)
    # e = 1 - 0.9 = 0.1; errSum = 0.1*0.01 = 0.001; dErr = (0.1 - 0)/0.01 = 10 (the chapter's lastError 0)
    # u = 0.15 + 0.002 + 2.0
    assert law.update(1.0, 0.9, 0.01) == pytest.approx(2.152, abs=1e-12)
    # e = 0.08; errSum = 0.001 + 0.0008 = 0.0018; dErr = (0.08 - 0.1)/0.01 = -2
    # u = 0.12 + 0.0036 - 0.4
    assert law.update(1.0, 0.92, 0.01) == pytest.approx(-0.2764, abs=1e-12)
    assert law.err_sum == pytest.approx(0.0018, abs=1e-15)
    # dt 0.02: e = 0.05; errSum = 0.0018 + 0.001 = 0.0028; dErr = (0.05 - 0.08)/0.02 = -1.5
    # u = 0.075 + 0.0056 - 0.3
    assert law.update(1.0, 0.95, 0.02) == pytest.approx(-0.2194, abs=1e-12)
    # a negative error: e = -0.2; errSum = 0.0028 - 0.002 = 0.0008; dErr = (-0.2 - 0.05)/0.01 = -25
    # u = -0.3 + 0.0016 - 5.0 = -5.2984 -> clamped at -pi (the one saturated step)
    assert law.update(1.0, 1.2, 0.01) == pytest.approx(-math.pi)
    assert law.err_sum == pytest.approx(0.0008, abs=1e-15)


def test_output_limits():
    law = PidLaw(kp=10.0, ki=0.0, output_min=-1.0, output_max=2.0)
    law.reset(0.0)
    assert law.update(5.0, 0.0, 0.01) == 2.0
    assert law.update(-5.0, 0.0, 0.01) == -1.0
    with pytest.raises(ValueError):
        PidLaw(output_min=1.0, output_max=1.0)


def test_dt_not_positive_is_guarded():
    law = PidLaw(kp=1.0, ki=1.0, kd=1.0)
    law.reset(0.0)
    for dt in (0.0, -0.01):
        out = law.update(1.0, 0.0, dt)
        assert math.isfinite(out) and out == pytest.approx(1.0)   # P only, nothing integrated
    assert law.err_sum == 0.0 and law.last_error == 0.0


def test_chapter_clamp_is_on_err_sum_not_on_ki_times_err_sum():
    law = PidLaw(kp=0.0, ki=0.1)
    law.reset(0.0)
    for _ in range(1000):
        out = law.update(1.0, 0.0, 0.01)   # errSum would reach 10 without the clamp
    assert law.err_sum == pytest.approx(math.pi)
    assert out == pytest.approx(0.1 * math.pi)   # the 0.31 cap: the chapter clamps errSum, not ki * errSum


def test_integral_carries_over_a_reset():
    law = PidLaw(kp=0.0, ki=1.0)
    law.reset(0.0)
    law.update(1.0, 0.0, 0.1)
    law.reset(0.5)
    assert law.err_sum == pytest.approx(0.1)


def saturating_run(mode, steps=300):
    law = PidLaw(kp=1.0, ki=1.0, output_min=-1.0, output_max=1.0, anti_windup=mode, tracking_gain=2.0)
    law.reset(0.0)
    for _ in range(steps):
        law.update(10.0, 0.0, 0.01)   # error 10 for 3 s: the output saturates at once
    return law


def test_a_restart_forgets_the_integral_and_keeps_the_gains():
    law = PidLaw(kp=1.5, ki=0.1)
    law.reset(0.0)
    for _ in range(100):
        law.update(1.0, 0.0, 0.01)
    assert law.err_sum > 0.9
    law.restart()
    law.reset(0.0)
    assert law.err_sum == 0.0 and (law.kp, law.ki) == (1.5, 0.1)
    assert law.update(1.0, 0.0, 0.0) == pytest.approx(1.5)   # the first step: kp * e alone


def test_clamp_mode_winds_up_to_the_limit():
    assert saturating_run('clamp').err_sum == pytest.approx(1.0)


def test_conditional_mode_does_not_integrate_while_saturated():
    law = saturating_run('conditional')
    assert law.err_sum == 0.0
    # The error reverses: integrating again pulls the output out of saturation.
    out = law.update(-0.5, 0.0, 0.01)
    assert law.err_sum == pytest.approx(-0.005) and out == pytest.approx(-0.505)


def test_back_calculation_tracks_the_saturated_output():
    law = saturating_run('back_calculation')
    # Steady state: e + kb*(u_sat - u_raw)/ki = 0 -> u_raw = 1 + e*ki/kb = 6, so the integral used in
    # u_raw is 6 - kp*e = -4 and the stored one, before this step's e*dt, is -4 - 0.1.
    assert law.err_sum == pytest.approx(-4.1, abs=0.02)


def test_windup_recovery_is_faster_with_anti_windup():
    def steps_to_leave_saturation(mode):
        law = PidLaw(kp=1.0, ki=5.0, output_min=-1.0, output_max=1.0, anti_windup=mode)
        law.reset(0.0)
        for _ in range(200):
            law.update(0.5, 0.0, 0.01)
        for n in range(1, 1000):
            if law.update(0.0, 0.1, 0.01) < 1.0 - 1e-9:
                return n
        return 1000
    assert steps_to_leave_saturation('conditional') < steps_to_leave_saturation('clamp')


def test_derivative_on_error_kicks_and_on_measurement_does_not():
    kicks = {}
    for source in ('error', 'measurement'):
        law = PidLaw(kp=0.0, ki=0.0, kd=0.1, output_min=-100, output_max=100, derivative_on=source)
        law.reset(0.0)
        law.update(0.0, 0.0, 0.01)
        kicks[source] = law.update(1.0, 0.0, 0.01)   # setpoint steps, the measurement does not move
    assert kicks['error'] == pytest.approx(10.0)
    assert kicks['measurement'] == 0.0
    law = PidLaw(kp=0.0, ki=0.0, kd=0.1, output_min=-100, output_max=100, derivative_on='measurement')
    law.reset(0.0)
    assert law.update(1.0, 0.2, 0.01) == pytest.approx(-2.0)   # -kd * dy/dt


def test_derivative_filter_smooths_a_kick():
    law = PidLaw(kp=0.0, ki=0.0, kd=1.0, output_min=-100, output_max=100, derivative_filter=0.09)
    law.reset(0.0)
    law.update(0.0, 0.0, 0.01)
    # raw derivative 100; alpha = 0.01 / (0.09 + 0.01) = 0.1
    assert law.update(1.0, 0.0, 0.01) == pytest.approx(10.0)
    assert law.update(1.0, 0.0, 0.01) == pytest.approx(9.0)   # raw 0: decays by alpha


def law_on_the_way(**options):
    """A law 0.5 s into a step with the servo held at 0.6 (error 0.4 every step)."""
    law = PidLaw(kp=1.5, ki=0.1, kd=0.0, **options)
    law.reset(0.0)
    for _ in range(50):
        law.update(1.0, 0.6, 0.01)
    return law


def test_gain_change_is_bumpless():
    law = law_on_the_way()
    before = law.update(1.0, 0.6, 0.01)
    law.set_gains(3.0, 0.5, 0.0)
    after = law.update(1.0, 0.6, 0.0)   # same error, no time elapsed: no bump allowed
    assert after == pytest.approx(before)


def test_gain_change_fades_in_and_leaves_the_integral_alone():
    law = law_on_the_way(gain_transfer_time=0.5)
    before = law.update(1.0, 0.6, 0.01)
    err_sum = law.err_sum
    law.set_gains(3.0, 0.5, 0.0)
    assert law.err_sum == err_sum
    new_gains = lambda: 3.0 * 0.4 + 0.5 * law.err_sum   # noqa: E731 (the law with the new gains, no transfer)
    held = before - new_gains()
    # each step takes exp(-dt / 0.5) of what is left of the step the new gains make
    step = law.update(1.0, 0.6, 0.01)
    assert step - new_gains() == pytest.approx(held * math.exp(-0.01 / 0.5))
    for _ in range(300):   # 3 s: six time constants
        out = law.update(1.0, 0.6, 0.01)
    assert out - new_gains() == pytest.approx(held * math.exp(-3.01 / 0.5))
    assert abs(out - new_gains()) < 0.01 * abs(held)


def test_a_large_gain_change_does_not_pin_the_integral():
    # Absorbed into errSum, kp 1.5 -> 2.25 at an error of -1 would need errSum += 7.5: past its clamp.
    law = PidLaw(kp=1.5, ki=0.1)
    law.reset(0.0)
    law.update(-1.0, 0.0, 0.01)
    err_sum = law.err_sum
    before = law.update(-1.0, 0.0, 0.0)
    law.set_gains(2.25, 0.1, 0.0)
    assert law.err_sum == err_sum
    assert law.update(-1.0, 0.0, 0.0) == pytest.approx(before)


def test_gain_change_with_ki_zero_is_bumpless_too():
    law = law_on_the_way()
    before = law.update(1.0, 0.6, 0.01)
    law.set_gains(3.0, 0.0, 0.0)
    assert law.update(1.0, 0.6, 0.0) == pytest.approx(before)


def test_gain_change_of_a_saturated_output_holds_the_limit():
    law = PidLaw(kp=10.0, ki=0.1, output_min=-1.0, output_max=1.0)
    law.reset(0.0)
    assert law.update(1.0, 0.0, 0.01) == 1.0   # raw 10
    law.set_gains(5.0, 0.1, 0.0)               # raw 5: saturated still, nothing to fade
    assert law.update(1.0, 0.0, 0.0) == 1.0
    law.set_gains(0.5, 0.1, 0.0)               # raw 0.5: fades in from the limit the servo got, not from 5
    assert law.update(1.0, 0.0, 0.0) == pytest.approx(1.0)
    assert law.update(1.0, 0.0, 0.01) < 1.0


def test_gain_transfer_time_zero_is_a_plain_change():
    law = law_on_the_way(gain_transfer_time=0.0)
    before = law.update(1.0, 0.6, 0.01)
    law.set_gains(3.0, 0.1, 0.0)
    assert law.update(1.0, 0.6, 0.0) == pytest.approx(before + 1.5 * 0.4)


def test_a_restart_drops_a_gain_change_still_fading():
    law = law_on_the_way()
    law.set_gains(3.0, 0.5, 0.0)
    law.restart()
    law.reset(0.0)
    assert law.update(1.0, 0.0, 0.0) == pytest.approx(3.0)   # kp * e alone


def servo_move(until, change_at=None, new_kp=2.25, goal=-0.5, period=0.01):
    """The chapter's PID on a servo driven by speed (an integrator, the command held for a period), from
    0 to ``goal``, kp changed ``change_at`` s into the move (None: never). Returns the error ``until`` s
    into the move and the largest step of the command after the first."""
    law, position, commands = PidLaw(), 0.0, []
    law.reset(position)
    for k in range(int(round(until / period)) + 1):
        if change_at is not None and k == int(round(change_at / period)):
            law.set_gains(new_kp, law.ki, law.kd)
        commands.append(law.update(goal, position, period if k else 0.0))
        position += commands[-1] * period
    return goal - position, max(abs(b - a) for a, b in zip(commands[1:], commands[2:]))


def test_a_kp_change_early_in_a_move_leaves_no_lasting_offset():
    # kp 1.5 -> 2.25 0.33 s into a move to -0.5 (the error about -0.3): 4 s later the servo stands as
    # close to its goal as without the change, and no command step is a bump (a plain change: 0.23)
    changed, step = servo_move(4.33, change_at=0.33)
    unchanged, _ = servo_move(4.33)
    assert abs(changed) <= abs(unchanged) + 0.02, (changed, unchanged)
    assert step < 0.05


def test_gain_change_rejects_nonsense():
    law = PidLaw()
    for gains in ((-1.0, 0.1, 0.0), (1.0, float('nan'), 0.0)):
        with pytest.raises(ValueError):
            law.set_gains(*gains)
    assert (law.kp, law.ki, law.kd) == (1.5, 0.1, 0.0)


@pytest.mark.parametrize('kwargs', [dict(anti_windup='nope'), dict(derivative_on='x'),
                                    dict(derivative_filter=-1.0), dict(gain_transfer_time=-0.5),
                                    dict(gain_transfer_time=float('nan')), dict(gain_transfer_time=math.inf),
                                    dict(output_min=2.0, output_max=-2.0)])
def test_constructor_rejects_nonsense(kwargs):
    with pytest.raises(ValueError):
        PidLaw(**kwargs)
