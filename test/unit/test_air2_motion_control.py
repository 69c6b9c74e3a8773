"""The scheduled fuzzy controllers on an ideal-kinematics plant: set-points by inverse kinematics per
mode, 8 fuzzy controllers per motion controller, convergence with weak motors (which the encoders see),
slip (which only the IMU sees) and IMU noise, and the wheels never driven while the steering is off.
The controllers are built from the shipped config/air2_control.yaml (gains, thresholds, IMU filter)."""
import math
import random

import pytest
import yaml

from tutorial_controller.air2 import motion_control as mc
from tutorial_controller.air2.kinematics import WHEELS, CrossKinematics
from tutorial_controller.air2.sequencer import DRIVING, StopSteerDrive
from tutorial_controller.air2.switcher import FREE, LINEAR, ORIENTATION, STOP, GoalError, Switcher
from tutorial_controller.resources import package_file

DT = 0.01
WHEEL_DEF = package_file('config', 'fuzzy', 'air2_wheel_speed.yaml')
STEER_DEF = package_file('config', 'fuzzy', 'air2_steering.yaml')


with open(package_file('config', 'air2_control.yaml')) as _f:
    SHIPPED = yaml.safe_load(_f)
with open(package_file('config', 'air2.yaml')) as _f:
    GEOMETRY = yaml.safe_load(_f)


def make_kinematics():
    return CrossKinematics(half_span=GEOMETRY['half_span'], wheel_radius=GEOMETRY['wheel_radius'])


def make_control():
    """The server's controller with the shipped settings (its build_control, without ROS)."""
    c = SHIPPED
    return mc.build(make_kinematics(),
                    Switcher(c['linear_threshold'], c['angular_threshold'], c['max_linear_speed'],
                             c['max_angular_speed']),
                    StopSteerDrive(c['stop_speed'], c['steer_tolerance'], c['resteer_threshold'], c['stop_timeout']),
                    WHEEL_DEF, STEER_DEF, c['gains'], max_wheel_speed=c['max_wheel_speed'])


class IdealPlant(object):
    """Servos slew toward their command at <= 3 rad/s with a 30 ms lag, motors follow ``motor_gain`` times
    their command with a 50 ms lag (weak motors: the encoders read what the wheels really do). The body
    moves by the kinematics times ``slip``, which the encoders cannot see: the odometry is the encoder
    readings through the forward kinematics, as air2_odometry computes it; only the IMU (Gaussian noise,
    the server's low-pass of the shipped time constant) measures the true theta_dot."""

    def __init__(self, slip=1.0, motor_gain=1.0, imu_noise=0.0, seed=1):
        self.kin = make_kinematics()
        self.steering, self.rates, self.wheels = [0.0] * 4, [0.0] * 4, [0.0] * 4
        self.slip, self.motor_gain, self.imu_noise = slip, motor_gain, imu_noise
        self.random = random.Random(seed)
        self.imu_filtered = None

    def encoder_velocity(self):
        return tuple(self.kin.forward(self.steering, self.wheels))

    def true_velocity(self):
        return tuple(self.slip * v for v in self.encoder_velocity())

    def step(self, command):
        for i in range(4):
            wanted = (command.steering[i] - self.steering[i]) / 0.03
            rate = max(-3.0, min(3.0, wanted))
            self.rates[i] = rate
            self.steering[i] += rate * DT
            self.wheels[i] += (self.motor_gain * command.wheel_speeds[i] - self.wheels[i]) * DT / 0.05

    def measure(self):
        imu = self.true_velocity()[2] + self.random.gauss(0.0, self.imu_noise)
        alpha = 1.0 - math.exp(-DT / SHIPPED['imu_time_constant'])
        self.imu_filtered = imu if self.imu_filtered is None else self.imu_filtered + alpha * (imu - self.imu_filtered)
        return mc.Measurement(self.encoder_velocity(), self.imu_filtered, list(self.steering), list(self.rates),
                              list(self.wheels))


def run(control, plant, seconds, log=None):
    for _ in range(int(round(seconds / DT))):
        measurement = plant.measure()
        command = control.tick(measurement, DT)
        if log is not None:
            log.append((command, measurement))
        plant.step(command)
    return plant.true_velocity()


# --- inverse kinematics of each mode's set-points ---------------------------------------------------
@pytest.mark.parametrize('goal, steering, rolling', [
    ((0.05, 0.0, 0.0), [0.0] * 4, [(0.05, 0.0)] * 4),                   # x_dot: all forward at 1 rad/s
    ((0.0, 0.05, 0.0), [math.pi / 2] * 4, [(0.0, 0.05)] * 4),           # y_dot: all to the left
    ((0.05, 0.05, 0.0), [math.pi / 4] * 4, [(0.05, 0.05)] * 4),         # x_dot + y_dot: diagonal
    # theta_dot: the chapter's pose, front and rear across (+-90 degrees, one line), left and right along
    ((0.0, 0.0, 0.1), [math.pi / 2, math.pi / 2, 0.0, 0.0], [(0, 0.018), (0, -0.018), (-0.018, 0), (0.018, 0)]),
])
def test_inverse_kinematics_of_the_set_points(goal, steering, rolling):
    kin = make_kinematics()
    beta, omega = kin.inverse(*goal)
    assert [abs(b) for b in beta] == pytest.approx(steering, abs=1e-9)
    for b, w, (vx, vy) in zip(beta, omega, rolling):
        assert (kin.wheel_radius * w * math.cos(b), kin.wheel_radius * w * math.sin(b)) == \
            pytest.approx((vx, vy), abs=1e-12)


def test_free_motion_set_point_steers_each_wheel_differently():
    beta, omega = make_kinematics().inverse(0.05, 0.0, 0.1)
    # front and rear wheels also carry the rotation sideways; left and right roll forward at other speeds
    assert beta[0] == pytest.approx(math.atan2(0.018, 0.05))
    assert beta[1] == pytest.approx(-math.atan2(0.018, 0.05))
    assert list(beta[2:]) == pytest.approx([0.0, 0.0])
    assert list(omega[2:]) == pytest.approx([(0.05 - 0.018) / 0.05, (0.05 + 0.018) / 0.05])


# --- the controllers ---------------------------------------------------------------------------------
def test_three_motion_controllers_of_eight_fuzzy_controllers_each():
    control = make_control()
    assert set(control.controllers) == {LINEAR, ORIENTATION, FREE}
    for controller in control.controllers.values():
        assert len(controller.wheels) == 4 and len(controller.steering) == 4
    assert len(control.all_controllers) == 24
    assert len({id(c) for c in control.all_controllers}) == 24    # each keeps its own state


def test_rate_damped_steering_law_accumulates_and_clamps():
    compiled = mc.load_compiled(STEER_DEF)
    law = mc.RateDampedFuzzyLaw(compiled)
    law.reset(1.5)
    for _ in range(20):
        law.step(3.0, 0.0)          # a big positive error keeps adding, up to the servo's range
    assert law.u == pytest.approx(compiled.definition.law_limits[1])
    law.reset(0.0)
    assert law.step(0.0, 0.0) == pytest.approx(0.0, abs=1e-12)
    assert law.step(-0.5, 0.0) < 0.0
    # closing fast on the target (e > 0, ce < 0) adds less than holding still at the same error
    law.reset(0.0)
    damped = law.step(0.3, -0.05)
    law.reset(0.0)
    assert 0.0 <= damped < law.step(0.3, 0.0)


def test_a_step_of_no_time_keeps_the_steering_commands():
    # a goal's first step is taken at once (dt 0): with ce = -rate * 0 it would be an undamped step
    controller = make_control().controllers[LINEAR]
    for c, u in zip(controller.steering, (0.1, -0.2, 0.3, 0.0)):
        c.reset(u)
    measurement = mc.Measurement((0.0, 0.0, 0.0), 0.0, [0.0] * 4, [2.0] * 4, [0.0] * 4)
    assert controller.steer([1.0] * 4, measurement, 0.0) == pytest.approx([0.1, -0.2, 0.3, 0.0])
    assert controller.steer([1.0] * 4, measurement, 0.01) != pytest.approx([0.1, -0.2, 0.3, 0.0])


def mean_of_last(log, seconds, velocity):
    rows = [velocity(m) for _, m in log[-int(round(seconds / DT)):]]
    return [sum(r[k] for r in rows) / len(rows) for k in range(3)]


@pytest.mark.parametrize('goal, mode', [
    ((0.05, 0.0, 0.0), LINEAR), ((0.0, 0.05, 0.0), LINEAR), ((0.035, 0.035, 0.0), LINEAR),
    ((0.05, 0.0, 0.1), FREE),
])
def test_encoder_loops_settle_within_5_percent_despite_weak_motors(goal, mode):
    """The motors deliver 85 % of their command; the encoders see it and the corrections make it up:
    the true velocity (no slip here) settles within 5 % of each commanded component, the others near 0."""
    control, plant = make_control(), IdealPlant(motor_gain=0.85)
    assert control.set_goal(*goal) == mode
    log = []
    run(control, plant, 8.0, log)
    achieved = mean_of_last(log, 2.0, lambda m: m.odometry)   # slip 1: the encoders' velocity is the true one
    for k, (want, got) in enumerate(zip(goal, achieved)):
        # commanded: within 5 %; held at 0: within the experiment's drift / spin limits
        bound = 0.05 * abs(want) if want else (0.0025, 0.0025, 0.005)[k]
        assert abs(got - want) <= bound, (goal, achieved)
    assert all(c.mode == mode for c, _ in log)
    assert any(abs(c.u) > 0.05 for c in control.controllers[mode].wheels)   # corrections, not the feed-forward


def test_orientation_loop_closes_on_the_imu_despite_slip():
    """Slip of 15 % that the encoders cannot see, and IMU noise: the orientation loop closes on the IMU, so
    the true theta_dot settles within 5 % while the encoder odometry reads more."""
    goal = (0.0, 0.0, 0.1)
    control, plant = make_control(), IdealPlant(slip=0.85, imu_noise=0.02)
    assert control.set_goal(*goal) == ORIENTATION
    log = []
    run(control, plant, 12.0, log)
    true_theta = [plant.slip * m.odometry[2] for _, m in log[-300:]]
    assert sum(true_theta) / len(true_theta) == pytest.approx(0.1, rel=0.05)
    assert mean_of_last(log, 3.0, lambda m: m.odometry)[2] > 0.1 * 1.1   # the encoders overstate it
    assert all(c.mode == ORIENTATION for c, _ in log)


def test_linear_loop_cannot_see_slip():
    """What the encoder odometry cannot do: with 15 % slip the linear loop holds the *encoders* at the
    set-point and the robot really makes 85 % of it (the experiment, on the simulator's ground truth,
    is where real slip is judged)."""
    control, plant = make_control(), IdealPlant(slip=0.85)
    control.set_goal(0.05, 0.0, 0.0)
    log = []
    run(control, plant, 8.0, log)
    assert mean_of_last(log, 2.0, lambda m: m.odometry)[0] == pytest.approx(0.05, rel=0.05)
    assert plant.true_velocity()[0] == pytest.approx(0.85 * 0.05, rel=0.05)


def test_wheels_never_drive_while_steering_and_stop_before_it():
    control, plant = make_control(), IdealPlant()
    control.set_goal(0.05, 0.0, 0.0)
    run(control, plant, 3.0)
    control.set_goal(0.0, 0.05, 0.0)            # sideways: a quarter turn of every wheel
    log = []
    run(control, plant, 4.0, log)
    phases = [c.phase for c, _ in log]
    assert phases[0] == 'stopping' and 'steering' in phases and phases[-1] == DRIVING
    for command, measurement in log:
        if command.phase != DRIVING:
            assert command.wheel_speeds == [0.0] * 4
        if any(abs(w) > 0.05 for w in measurement.wheel_speeds):
            # wheels rolling: either still stopping (servos held forward) or driving (servos in place)
            assert command.phase == 'stopping' or all(
                abs(b - math.pi / 2) <= 0.05 for b in measurement.steering)
    stopping = [c for c, _ in log if c.phase == 'stopping']
    assert all(c.steering == pytest.approx([0.0] * 4, abs=0.03) for c in stopping)
    assert plant.true_velocity()[1] == pytest.approx(0.05, rel=0.05)


class ScrubbingServoPlant(IdealPlant):
    """The left servo crawls at 0.3 rad/s (scrubbing on the tank) while its command slews at 3 rad/s."""

    def step(self, command):
        super(ScrubbingServoPlant, self).step(command)
        left = WHEELS.index('left')
        self.steering[left] -= self.rates[left] * DT
        self.rates[left] = max(-0.3, min(0.3, self.rates[left]))
        self.steering[left] += self.rates[left] * DT


def test_a_lagging_servo_preempted_mid_swing_is_steered_before_the_wheels_roll():
    control, plant = make_control(), ScrubbingServoPlant()
    control.set_goal(0.05, 0.0, 0.0)
    run(control, plant, 3.0)
    control.set_goal(0.0, 0.05, 0.0)           # sideways: the left servo's command runs far ahead of it
    run(control, plant, 0.5)
    assert 0.1 < plant.steering[WHEELS.index('left')] < math.pi / 4
    control.set_goal(0.035, 0.035, 0.0)        # diagonal, while the left servo is still short of it
    log = []
    run(control, plant, 6.0, log)
    assert log[-1][0].phase == DRIVING
    for command, measurement in log:
        if any(abs(w) > 0.05 for w in measurement.wheel_speeds) and command.phase != 'stopping':
            assert all(abs(b - math.pi / 4) <= 0.05 for b in measurement.steering), measurement.steering


def test_orientation_mode_uses_the_chapter_pose():
    control, plant = make_control(), IdealPlant()
    control.set_goal(0.0, 0.0, 0.1)
    run(control, plant, 4.0)
    assert [abs(b) for b in plant.steering] == pytest.approx([math.pi / 2, math.pi / 2, 0.0, 0.0], abs=0.02)


def test_orientation_feedback_is_the_imu_not_the_odometry():
    controller = make_control().controllers[ORIENTATION]
    measurement = mc.Measurement((0.01, 0.02, 0.5), 0.1, [0.0] * 4, [0.0] * 4, [0.0] * 4)
    assert controller.feedback(measurement) == (0.01, 0.02, 0.1)
    assert make_control().controllers[LINEAR].feedback(measurement) == (0.01, 0.02, 0.5)


def test_stop_goal_stops_the_wheels_and_holds_the_steering():
    control, plant = make_control(), IdealPlant()
    control.set_goal(0.035, 0.035, 0.0)
    run(control, plant, 3.0)
    assert control.set_goal(0.0, 0.0, 0.0) == STOP
    log = []
    run(control, plant, 1.0, log)
    assert all(c.wheel_speeds == [0.0] * 4 for c, _ in log)
    assert plant.steering == pytest.approx([math.pi / 4] * 4, abs=0.02)


def test_bad_goal_leaves_the_running_goal_alone():
    control, plant = make_control(), IdealPlant()
    control.set_goal(0.05, 0.0, 0.0)
    run(control, plant, 1.0)
    with pytest.raises(GoalError):
        control.set_goal(float('nan'), 0.0, 0.0)
    assert control.goal == (0.05, 0.0, 0.0) and control.mode == LINEAR


def test_switching_mode_is_bumpless_for_the_servos():
    control, plant = make_control(), IdealPlant()
    control.set_goal(0.05, 0.0, 0.0)
    run(control, plant, 3.0)
    before = list(plant.steering)
    control.set_goal(0.05, 0.0, 0.1)     # free: front and rear turn 20 degrees, after the wheels stop
    command = control.tick(plant.measure(), DT)
    assert command.mode == FREE and command.phase == 'stopping'
    assert command.steering == pytest.approx(before, abs=0.01)


# --- the IMU filter -------------------------------------------------------------------------------------
def test_low_pass_starts_at_the_first_sample_and_is_exact_for_any_step():
    from tutorial_controller.air2.filters import LowPass
    lp = LowPass(0.5)
    assert lp.update(0.1, 0.01) == 0.1
    # a step input: after one time constant the output has covered 1 - 1/e, in 100 small steps or 1 big one
    fine, coarse = LowPass(0.5), LowPass(0.5)
    fine.update(0.0, 0.0), coarse.update(0.0, 0.0)
    for _ in range(50):
        fine.update(1.0, 0.01)
    assert fine.value == pytest.approx(1 - math.exp(-1))
    assert coarse.update(1.0, 0.5) == pytest.approx(1 - math.exp(-1))


def test_low_pass_cuts_the_imu_noise_and_rejects_nan():
    from tutorial_controller.air2.filters import LowPass
    lp, rng = LowPass(0.5), random.Random(3)
    out = [lp.update(0.1 + rng.gauss(0.0, 0.02), 0.01) for _ in range(3000)][500:]
    mean = sum(out) / len(out)
    std = math.sqrt(sum((v - mean) ** 2 for v in out) / len(out))
    assert mean == pytest.approx(0.1, abs=0.002)
    assert std < 0.02 / 6            # sqrt(2 tau / dt) = 10 in theory
    before = lp.value
    assert lp.update(float('nan'), 0.01) is None and lp.value == before
    with pytest.raises(ValueError):
        LowPass(0.0)


def test_reset_starts_a_new_world_from_its_measured_steering():
    control = make_control()
    control.set_goal(0.0, 0.05, 0.0)
    run(control, IdealPlant(), 4.0)
    assert control.sequencer.phase == DRIVING
    control.reset()   # a simulator restart: the new world's servos are at 0, the wheels still
    assert (control.goal, control.mode, control.active) == (None, STOP, None)
    plant, log = IdealPlant(), []
    control.set_goal(0.0, 0.05, 0.0)                 # the same goal: without the reset it would just drive
    run(control, plant, 4.0, log)
    first, _ = log[0]
    assert first.phase != DRIVING and first.wheel_speeds == [0.0] * 4
    assert first.steering == pytest.approx([0.0] * 4, abs=0.05)   # from the new servos, not the old commands
    for command, measurement in log:
        if any(abs(b - math.pi / 2) > 0.05 for b in measurement.steering):
            assert command.wheel_speeds == [0.0] * 4
    assert plant.true_velocity()[1] == pytest.approx(0.05, rel=0.05)
