"""The AIR-2 PyBullet world: conventions shared with the kinematics, adhesion at work, parameters."""
import math
import os

import numpy as np
import pybullet
import pytest
import yaml

from tutorial_controller import params as P
from tutorial_controller.air2.kinematics import CrossKinematics
from tutorial_controller.air2.plant import (PHYSICAL_PARAMS, Air2Plant, body_twist, default_urdf_path,
                                            imu_reading, matrix_to_quaternion, tangent_frame)

ROOT = os.path.join(os.path.dirname(__file__), '..', '..')
STEP = 1.0 / 200
DEFAULTS = P.validate(PHYSICAL_PARAMS, {})


@pytest.fixture
def make_plant():
    plants = []

    def make(**overrides):
        plant = Air2Plant(default_urdf_path(), dict(DEFAULTS, **overrides), STEP)
        plants.append(plant)
        return plant
    yield make
    for plant in plants:
        plant.close()


def run(plant, seconds):
    for _ in range(int(round(seconds / STEP))):
        plant.step()


def body_velocity(plant):
    _, q, v, w = plant.base_state()
    linear, angular = body_twist(plant.rotation(q), v, w)
    return linear[0], linear[1], angular[2]


def test_config_file_holds_the_code_defaults():
    with open(os.path.join(ROOT, 'config', 'air2.yaml')) as f:
        config = yaml.safe_load(f)
    assert {p.name for p in PHYSICAL_PARAMS} == set(config)
    assert P.validate(PHYSICAL_PARAMS, config) == DEFAULTS


def test_tangent_frame_is_right_handed_with_x_up_the_tank():
    frame = tangent_frame(0.0, 0.0)
    np.testing.assert_allclose(frame @ frame.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(frame) == pytest.approx(1.0)
    np.testing.assert_allclose(frame[:, 0], [0, 0, 1], atol=1e-12)   # front wheel up
    np.testing.assert_allclose(frame[:, 2], [1, 0, 0], atol=1e-12)   # out of the tank
    turned = tangent_frame(math.radians(30), math.radians(90))
    np.testing.assert_allclose(turned[:, 2], [math.cos(math.radians(30)), 0, 0.5], atol=1e-12)
    assert turned[2, 0] == pytest.approx(0.0, abs=1e-12)               # heading 90: x level


def test_matrix_to_quaternion_round_trips_through_pybullet():
    rng = np.random.default_rng(3)
    for _ in range(200):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        matrix = np.array(pybullet.getMatrixFromQuaternion(q.tolist())).reshape(3, 3)
        back = np.array(matrix_to_quaternion(matrix))
        assert abs(abs(np.dot(back, q)) - 1.0) < 1e-9


def test_imu_at_rest_reads_gravity_upwards_in_the_body():
    frame = tangent_frame(0.0, 0.0)
    gyro, accel = imu_reading(frame, [0, 0, 0], [0, 0, 0], 0.01, [0, 0, 0.2], 9.81)
    np.testing.assert_allclose(accel, [9.81, 0, 0], atol=1e-12)   # body x is up on the wall
    np.testing.assert_allclose(gyro, frame.T @ [0, 0, 0.2])
    _, accel = imu_reading(np.eye(3), [0, 0, -0.0981], [0, 0, 0], 0.01, [0, 0, 0], 9.81)
    np.testing.assert_allclose(accel, [0, 0, 0], atol=1e-12)       # free fall reads nothing


def test_limits_come_from_the_urdf_and_its_geometry_is_checked(make_plant):
    plant = make_plant()
    assert plant.steer_limits == pytest.approx((-1.5708, 1.5708))
    assert (plant.steer_torque, plant.steer_max_speed, plant.wheel_torque, plant.wheel_max_speed) == (5, 3, 3, 4)
    with pytest.raises(ValueError, match='wheel_radius'):
        make_plant(wheel_radius=0.06)
    with pytest.raises(ValueError, match='half_span'):
        make_plant(half_span=0.2)


@pytest.mark.parametrize('heading', [0.0, 15.0, 45.0, 90.0])
def test_held_wheels_keep_it_on_the_vertical_wall_at_any_heading(make_plant, heading):
    # 15 degrees is where a position hold (wheel_hold: position) slips and turns
    plant = make_plant(start_heading=heading)
    run(plant, 1.0)
    start, start_q = plant.base_state()[:2]
    run(plant, 10.0)
    position, q = plant.base_state()[:2]
    turned = plant.rotation(start_q).T @ plant.rotation(q)
    assert np.linalg.norm(position - start) < 0.001
    assert abs(math.degrees(math.atan2(turned[1, 0], turned[0, 0]))) < 0.05
    assert np.all(np.abs(plant.wheel_gaps()) < 0.001)


def test_without_adhesion_it_falls(make_plant):
    plant = make_plant(adhesion=False)
    start = plant.base_state()[0]
    run(plant, 1.0)
    assert start[2] - plant.base_state()[0][2] > 1.0
    assert np.all(plant.wheel_gaps() > 0.05)


def test_a_zero_speed_command_holds_the_wheel_where_it_is(make_plant):
    plant = make_plant()
    for i in range(4):
        plant.command_wheel_speed(i, 1.0)
    run(plant, 1.0)
    for i in range(4):
        plant.command_wheel_speed(i, 0.0)
    run(plant, 0.2)
    held = plant.joint_states()[0][4:]
    run(plant, 5.0)
    np.testing.assert_allclose(plant.joint_states()[0][4:], held, atol=0.01)


@pytest.mark.parametrize('xi', [(0.08, 0.0, 0.0), (0.0, 0.06, 0.0), (-0.05, -0.05, 0.0), (0.0, 0.0, 0.1)])
def test_inverse_kinematics_drives_the_plant_as_commanded(make_plant, xi):
    # The contract between kinematics.py and the URDF: axes, signs and the steering convention agree.
    plant = make_plant()
    kin = CrossKinematics(DEFAULTS['half_span'], DEFAULTS['wheel_radius'], plant.steer_limits)
    steering, speeds = kin.inverse(*xi)
    for i in range(4):
        plant.command_steering(i, steering[i])
    run(plant, 1.5)
    for i in range(4):
        plant.command_wheel_speed(i, speeds[i])
    run(plant, 2.0)
    measured = body_velocity(plant)
    np.testing.assert_allclose(measured, xi, atol=0.05 * max(abs(v) for v in xi) + 1e-3)
    # and the encoders' forward kinematics sees the same
    positions, velocities = plant.joint_states()
    np.testing.assert_allclose(kin.forward(positions[:4], velocities[4:]), measured, atol=2e-3)
