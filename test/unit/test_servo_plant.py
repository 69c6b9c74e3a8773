"""The PyBullet servo plant in both command modes, with no ROS."""
import math

import pytest

from tutorial_controller.servo.plant import ServoPlant, default_urdf_path

STEP = 1e-3


@pytest.fixture
def velocity_plant():
    with ServoPlant(command_mode='velocity', time_step=STEP) as plant:
        yield plant


@pytest.fixture
def position_plant():
    with ServoPlant(command_mode='position', time_step=STEP) as plant:
        yield plant


def run(plant, seconds):
    plant.step(int(round(seconds / STEP)))


def test_limits_come_from_the_urdf():
    with ServoPlant(time_step=STEP) as plant:
        assert plant.joint_name == 'servo_joint'
        assert plant.max_torque == pytest.approx(0.2)
        assert plant.max_velocity == pytest.approx(6.0)
        assert plant.lower_limit < -math.pi and plant.upper_limit > math.pi
        assert plant.inertia == pytest.approx(5e-4)      # the URDF's, not one PyBullet made up from the box


def test_starts_at_rest_and_stays_there(velocity_plant, position_plant):
    for plant in (velocity_plant, position_plant):
        run(plant, 0.5)
        assert plant.position == pytest.approx(0.0, abs=1e-9)
        assert plant.velocity == pytest.approx(0.0, abs=1e-9)


def test_velocity_mode_reaches_the_commanded_speed(velocity_plant):
    assert velocity_plant.set_command(2.0)
    run(velocity_plant, 0.1)
    assert velocity_plant.velocity == pytest.approx(2.0, rel=1e-3)
    start = velocity_plant.position
    run(velocity_plant, 1.0)
    assert velocity_plant.position - start == pytest.approx(2.0, rel=1e-3)   # no drag fighting the motor
    assert velocity_plant.set_command(-1.0)
    run(velocity_plant, 0.1)
    assert velocity_plant.velocity == pytest.approx(-1.0, rel=1e-3)


def test_velocity_mode_respects_speed_and_torque_limits(velocity_plant):
    assert velocity_plant.set_command(100.0)
    assert velocity_plant.command == pytest.approx(6.0)
    peak_torque = 0.0
    speeds = []
    for _ in range(100):
        velocity_plant.step()
        peak_torque = max(peak_torque, abs(velocity_plant.applied_torque))
        speeds.append(velocity_plant.velocity)
    assert max(speeds) <= 6.0 + 1e-9
    assert speeds[-1] == pytest.approx(6.0, rel=1e-6)
    assert peak_torque <= 0.2 + 1e-9
    # torque-limited acceleration: 0.2 N m / 5e-4 kg m^2 = 400 rad/s^2, so 6 rad/s takes 15 ms, not one step
    assert speeds[0] == pytest.approx(400.0 * STEP, rel=1e-3)
    assert next(i for i, v in enumerate(speeds) if v >= 6.0 - 1e-6) + 1 == pytest.approx(15, abs=1)


def test_position_mode_reaches_the_target_like_a_servo(position_plant):
    assert position_plant.set_command(1.0)
    t90 = None
    peak_speed = 0.0
    for i in range(2000):
        position_plant.step()
        peak_speed = max(peak_speed, abs(position_plant.velocity))
        if t90 is None and position_plant.position >= 0.9:
            t90 = (i + 1) * STEP
    assert 0.2 <= t90 <= 0.5
    assert peak_speed <= 6.0 + 1e-9
    assert position_plant.position == pytest.approx(1.0, abs=1e-3)
    assert position_plant.position <= 1.0 + 1e-9            # first order: no overshoot


def test_position_mode_holds_against_nothing_and_tracks_negative_targets(position_plant):
    assert position_plant.set_command(-2.5)
    run(position_plant, 3.0)
    assert position_plant.position == pytest.approx(-2.5, abs=1e-3)


def test_position_targets_beyond_the_travel_are_clipped(position_plant):
    assert position_plant.set_command(10.0)
    assert position_plant.command == pytest.approx(position_plant.upper_limit)
    run(position_plant, 3.0)
    assert position_plant.position == pytest.approx(position_plant.upper_limit, abs=1e-2)


@pytest.mark.parametrize('bad', [float('nan'), float('inf'), -float('inf'), None, 'fast'])
def test_non_finite_command_is_refused_and_the_last_one_kept(velocity_plant, bad):
    assert velocity_plant.set_command(1.5)
    assert not velocity_plant.set_command(bad)
    assert velocity_plant.command == 1.5
    run(velocity_plant, 0.1)
    assert velocity_plant.velocity == pytest.approx(1.5, rel=1e-3)


def test_reset_puts_the_joint_at_rest_holding(position_plant, velocity_plant):
    position_plant.set_command(1.0)
    run(position_plant, 1.0)
    position_plant.reset(-0.5)
    assert position_plant.position == pytest.approx(-0.5)
    run(position_plant, 0.5)
    assert position_plant.position == pytest.approx(-0.5, abs=1e-6)
    velocity_plant.set_command(3.0)
    run(velocity_plant, 0.2)
    velocity_plant.reset(0.25)
    run(velocity_plant, 0.5)
    assert velocity_plant.position == pytest.approx(0.25, abs=1e-6)
    assert velocity_plant.velocity == pytest.approx(0.0, abs=1e-9)


def test_hold_stops_or_holds_the_present_angle(velocity_plant, position_plant):
    velocity_plant.set_command(6.0)
    run(velocity_plant, 0.2)
    velocity_plant.hold()
    assert velocity_plant.command == 0.0
    run(velocity_plant, 0.1)
    assert velocity_plant.velocity == pytest.approx(0.0, abs=1e-9)
    position_plant.set_command(3.0)
    run(position_plant, 0.2)
    position_plant.hold()
    held = position_plant.command
    run(position_plant, 1.0)
    assert position_plant.position == pytest.approx(held, abs=0.02)   # stops within its braking distance


def test_plants_do_not_share_a_physics_world():
    with ServoPlant(command_mode='velocity', time_step=STEP) as a, \
            ServoPlant(command_mode='velocity', time_step=STEP) as b:
        a.set_command(1.0)
        b.set_command(-2.0)
        a.step(500)
        b.step(250)
        assert a.velocity == pytest.approx(1.0, rel=1e-3)
        assert b.velocity == pytest.approx(-2.0, rel=1e-3)
        assert a.position == pytest.approx(0.5, abs=0.01)
        assert b.position == pytest.approx(-0.5, abs=0.02)


def test_the_position_loop_does_not_depend_on_the_time_step():
    rises = []
    for step in (1e-3, 5e-4):
        with ServoPlant(command_mode='position', time_step=step) as plant:
            plant.set_command(1.0)
            plant.step(int(round(0.3 / step)))
            rises.append(plant.position)
    assert rises[0] == pytest.approx(rises[1], abs=0.01)


def test_bad_construction_is_a_clear_error(tmp_path):
    with pytest.raises(ValueError, match='command_mode'):
        ServoPlant(command_mode='torque')
    with pytest.raises(ValueError, match='time_step'):
        ServoPlant(time_step=0.0)
    with pytest.raises(ValueError, match='no URDF'):
        ServoPlant(urdf_path=str(tmp_path / 'missing.urdf'))
    with pytest.raises(ValueError, match='not in'):
        ServoPlant(joint_name='elbow')
    with pytest.raises(ValueError, match='outside'):
        ServoPlant(initial_position=5.0)


def test_the_chapter_pid_converges_only_on_velocity_commands():
    """The chapter's PID on this plant: kp 1.5, ki 0.1, integral clamped to +-pi, output to +-pi, at 100 Hz,
    1 rad step."""
    def pid_step_response(mode):
        with ServoPlant(command_mode=mode, time_step=STEP) as plant:
            integral, peak, t90 = 0.0, -math.inf, None
            for k in range(15000):          # the integral takes ~12 s to reach its clamp
                if k % 10 == 0:
                    error = 1.0 - plant.position
                    integral = min(max(integral + error * 0.01, -math.pi), math.pi)
                    plant.set_command(min(max(1.5 * error + 0.1 * integral, -math.pi), math.pi))
                plant.step()
                peak = max(peak, plant.position)
                if t90 is None and plant.position >= 0.9:
                    t90 = (k + 1) * STEP
            return t90, peak, plant.position

    t90, peak, final = pid_step_response('velocity')
    assert 0.8 <= t90 <= 1.8
    assert 0.02 <= peak - 1.0 <= 0.07                     # overshoot 3-7 %
    assert final == pytest.approx(1.0, abs=0.03)
    _, _, final = pid_step_response('position')
    assert 1.0 - final == pytest.approx(0.274, abs=0.005)  # the 27 % steady-state error: ki * pi caps at 0.31


def test_default_urdf_is_the_package_one():
    assert default_urdf_path().endswith('urdf/servo.urdf')


def _urdf():
    import xml.etree.ElementTree as ET
    return ET.parse(default_urdf_path()).getroot()


def test_urdf_is_one_revolute_servo_joint_with_hobby_servo_limits():
    robot = _urdf()
    links = {link.get('name') for link in robot.findall('link')}
    joints = robot.findall('joint')
    assert links == {'servo_body', 'horn'} and len(joints) == 1
    joint = joints[0]
    assert joint.get('name') == 'servo_joint' and joint.get('type') == 'revolute'
    assert (joint.find('parent').get('link'), joint.find('child').get('link')) == ('servo_body', 'horn')
    limit = joint.find('limit')
    assert float(limit.get('effort')) == pytest.approx(0.2)
    assert float(limit.get('velocity')) == pytest.approx(6.0)
    assert float(limit.get('lower')) < -math.pi and float(limit.get('upper')) > math.pi


def test_urdf_inertias_are_physical():
    for link in _urdf().findall('link'):
        inertial = link.find('inertial')
        assert float(inertial.find('mass').get('value')) > 0
        i = {k: float(v) for k, v in inertial.find('inertia').attrib.items()}
        ixx, iyy, izz = i['ixx'], i['iyy'], i['izz']
        assert min(ixx, iyy, izz) > 0
        # principal moments obey the triangle inequality (the tensor of a real body)
        assert ixx + iyy >= izz and iyy + izz >= ixx and ixx + izz >= iyy, link.get('name')


def test_urdf_passes_check_urdf_when_installed():
    import shutil
    import subprocess
    tool = shutil.which('check_urdf')
    if tool is None:
        pytest.skip('check_urdf (liburdfdom-tools) not installed')
    out = subprocess.run([tool, default_urdf_path()], capture_output=True, text=True, timeout=30)
    assert out.returncode == 0, out.stdout + out.stderr
    assert 'Successfully Parsed' in out.stdout


def test_command_bias_is_a_constant_disturbance():
    with ServoPlant(command_mode='velocity', time_step=STEP, command_bias=-0.3) as plant:
        assert plant.set_command(0.0)
        run(plant, 1.0)
        assert plant.velocity == pytest.approx(-0.3, rel=1e-3)   # turns on a 0 command
        assert plant.set_command(10.0)
        run(plant, 0.1)
        assert plant.velocity == pytest.approx(plant.max_velocity, rel=1e-3)   # clipped after the bias
    with ServoPlant(command_mode='position', time_step=STEP, command_bias=0.2) as plant:
        assert plant.set_command(0.5)
        run(plant, 2.0)
        assert plant.position == pytest.approx(0.7, abs=1e-3)
    with pytest.raises(ValueError, match='command_bias'):
        ServoPlant(time_step=STEP, command_bias=float('nan'))
