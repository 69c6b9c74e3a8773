"""The odometry's pure parts: reading the encoders out of a JointState, planar dead reckoning."""
import math

import pytest

from tutorial_controller.air2.dead_reckoning import DeadReckoning
from tutorial_controller.air2.kinematics import JOINT_NAMES
from tutorial_controller.air2.odometry import EncoderReader


def test_reader_picks_the_joints_by_name_in_wheel_order():
    names = list(reversed(JOINT_NAMES)) + ['extra_joint']
    positions = [float(i) for i in range(len(names))]
    velocities = [10.0 + i for i in range(len(names))]
    steering, speeds = EncoderReader().read(names, positions, velocities)
    # front/rear/left/right steer joints sit at indexes 7, 6, 5, 4 of the reversed list
    assert steering == [7.0, 6.0, 5.0, 4.0]
    assert speeds == [13.0, 12.0, 11.0, 10.0]


def test_reader_refuses_incomplete_or_non_finite_readings():
    reader = EncoderReader()
    with pytest.raises(ValueError, match='lacks front_steer_joint'):
        reader.read(JOINT_NAMES[1:], [0.0] * 7, [0.0] * 7)
    with pytest.raises(ValueError, match='8 names but 7 positions'):
        reader.read(JOINT_NAMES, [0.0] * 7, [0.0] * 8)
    with pytest.raises(ValueError, match='non-finite'):
        reader.read(JOINT_NAMES, [float('nan')] + [0.0] * 7, [0.0] * 8)


def test_dead_reckoning_straight_and_round():
    pose = DeadReckoning()
    for _ in range(100):
        pose.update(0.1, 0.0, 0.0, 0.1)
    assert (pose.x, pose.y, pose.yaw) == pytest.approx((1.0, 0.0, 0.0))
    # a full circle of radius 1 m: x_dot 0.1 m/s, theta_dot 0.1 rad/s, back at the start
    pose = DeadReckoning()
    steps = 2000
    dt = 2 * math.pi / 0.1 / steps
    for _ in range(steps):
        pose.update(0.1, 0.0, 0.1, dt)
    assert math.hypot(pose.x, pose.y) < 1e-6
    assert pose.yaw == pytest.approx(0.0, abs=1e-9)
    # sideways in the body frame after a quarter turn points along -x of the plane
    pose = DeadReckoning(yaw=math.pi / 2)
    pose.update(0.0, 1.0, 0.0, 1.0)
    assert (pose.x, pose.y) == pytest.approx((-1.0, 0.0))


def test_wheel_odometry_integrates_readings_and_skips_gaps():
    from tutorial_controller.air2.odometry import PARAMS, WheelOdometry
    from tutorial_controller.air2.kinematics import CrossKinematics
    from tutorial_controller.params import validate
    cfg = validate(PARAMS, {})
    kin = CrossKinematics(cfg['half_span'], cfg['wheel_radius'])
    steering, speeds = kin.inverse(0.1, 0.0, 0.0)
    unreadable, gaps = [], []
    odometry = WheelOdometry(cfg, unreadable.append, gaps.append)
    reading = lambda t: odometry.update(int(t * 1e9), JOINT_NAMES, list(steering) + [0.0] * 4,   # noqa: E731
                                        [0.0] * 4 + list(speeds))
    for k in range(11):                       # 1 s at 10 Hz: 0.1 m
        assert reading(0.1 * k) == pytest.approx((0.1, 0.0, 0.0), abs=1e-9)
    assert odometry.pose.x == pytest.approx(0.1)
    reading(0.1 * 10 + cfg['max_gap'] + 0.1)   # a gap longer than max_gap: not integrated, said once
    assert odometry.pose.x == pytest.approx(0.1) and len(gaps) == 1 and 'not integrated' in gaps[0]
    assert odometry.update(0, JOINT_NAMES[1:], [0.0] * 7, [0.0] * 7) is None and 'lacks' in unreadable[0]
