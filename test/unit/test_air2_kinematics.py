"""AIR-2 cross kinematics: IK and FK agree, the closed form is the least squares, the servo range holds."""
import math

import numpy as np
import pytest

from tutorial_controller.air2.kinematics import WHEELS, CrossKinematics, wrap_angle

KIN = CrossKinematics(half_span=0.18, wheel_radius=0.05)


def random_velocities(count, seed=4):
    rng = np.random.default_rng(seed)
    return rng.uniform([-0.1, -0.1, -0.1], [0.1, 0.1, 0.1], size=(count, 3))


def test_wheel_order_is_the_contract():
    assert WHEELS == ('front', 'rear', 'left', 'right')
    np.testing.assert_allclose(KIN.positions, [[0.18, 0], [-0.18, 0], [0, 0.18], [0, -0.18]])


def test_forward_of_inverse_is_identity_on_random_velocities():
    for xi in random_velocities(500):
        steering, speeds = KIN.inverse(*xi)
        np.testing.assert_allclose(KIN.forward(steering, speeds), xi, atol=1e-12)
        np.testing.assert_allclose(KIN.forward_least_squares(steering, speeds), xi, atol=1e-12)


def test_closed_form_equals_least_squares_on_arbitrary_readings():
    # Readings that no rigid motion explains (slip, noise): the two must still agree.
    rng = np.random.default_rng(7)
    for _ in range(500):
        steering = rng.uniform(-math.pi / 2, math.pi / 2, 4)
        speeds = rng.uniform(-3, 3, 4)
        np.testing.assert_allclose(KIN.forward(steering, speeds), KIN.forward_least_squares(steering, speeds),
                                   atol=1e-12)


def test_inverse_reproduces_each_contact_velocity():
    for xi in random_velocities(200, seed=11):
        steering, speeds = KIN.inverse(*xi)
        wanted = KIN.contact_velocities(*xi)
        got = np.stack((np.cos(steering), np.sin(steering)), axis=1) * (speeds * KIN.wheel_radius)[:, None]
        np.testing.assert_allclose(got, wanted, atol=1e-12)


def test_steering_stays_within_the_servo_range_by_reversing_the_wheel():
    low, high = KIN.steer_limits
    for xi in random_velocities(500, seed=5):
        steering, _ = KIN.inverse(*xi)
        assert np.all(steering >= low) and np.all(steering <= high)
    # Straight back: steer 0 and reverse, never turn the wheels round to 180 degrees.
    steering, speeds = KIN.inverse(-0.1, 0.0, 0.0)
    np.testing.assert_allclose(steering, 0.0, atol=1e-12)
    np.testing.assert_allclose(speeds, -0.1 / 0.05)
    # Back and to the right (direction -135 deg) becomes +45 deg reversed.
    steering, speeds = KIN.inverse(-0.1, -0.1, 0.0)
    np.testing.assert_allclose(steering, math.pi / 4)
    assert np.all(speeds < 0)


def test_pure_rotation_is_the_chapters_orientation_pose():
    steering, speeds = KIN.inverse(0.0, 0.0, 0.1)
    np.testing.assert_allclose(np.abs(steering[:2]), math.pi / 2)   # front and rear at 90 degrees
    np.testing.assert_allclose(steering[2:], 0.0, atol=1e-12)       # left and right at 0
    np.testing.assert_allclose(np.abs(speeds), 0.1 * 0.18 / 0.05)


def test_wider_range_prefers_the_angle_nearest_the_current_one():
    wide = CrossKinematics(0.18, 0.05, steer_limits=(-math.radians(120), math.radians(120)))
    # Rolling at 100 deg: from 80 deg go forward to 100; from -80 deg steer to -80 and reverse.
    direction = math.radians(100)
    angle, speed = wide.reachable_steering(direction, 1.0, current=math.radians(80))
    assert angle == pytest.approx(direction) and speed == 1.0
    angle, speed = wide.reachable_steering(direction, 1.0, current=math.radians(-80))
    assert angle == pytest.approx(math.radians(-80)) and speed == -1.0


def test_still_wheels_keep_their_current_angle():
    steering, speeds = KIN.inverse(0.0, 0.0, 0.0, current_steering=[0.3, -0.2, 1.0, 0.0])
    np.testing.assert_allclose(steering, [0.3, -0.2, 1.0, 0.0])
    np.testing.assert_allclose(speeds, 0.0)


def test_bad_input_is_refused_with_a_reason():
    with pytest.raises(ValueError, match='finite'):
        KIN.inverse(float('nan'), 0.0, 0.0)
    with pytest.raises(ValueError, match='span at least pi'):
        CrossKinematics(0.18, 0.05, steer_limits=(-1.0, 1.0))
    with pytest.raises(ValueError):
        CrossKinematics(0.0, 0.05)


def test_wrap_angle():
    assert wrap_angle(math.pi) == pytest.approx(-math.pi)
    assert wrap_angle(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
