"""The stop-steer-drive sequence: the wheels never roll while the steering changes."""
import math

import pytest

from tutorial_controller.air2.sequencer import DRIVING, STEERING, STOPPING, StopSteerDrive

FORWARD = [0.0] * 4
SIDEWAYS = [math.pi / 2] * 4
ROTATE = [math.pi / 2, math.pi / 2, 0.0, 0.0]   # the chapter's orientation pose


@pytest.fixture
def seq():
    return StopSteerDrive(stop_speed=0.05, steer_tolerance=0.02, resteer_threshold=0.05)


def drive_to(seq, steering, speeds=(1.0,) * 4):
    """Runs a goal through the sequence from standstill with ideal actuators; returns the phases seen."""
    seq.request(steering)
    phases = [seq.update(FORWARD if seq.held is None else seq.held, [0.0] * 4)]
    phases.append(seq.update(steering, [0.0] * 4))
    return phases


def test_first_goal_steers_then_drives(seq):
    assert seq.request(SIDEWAYS) == STOPPING
    # wheels already still: straight to steering, the servos told to go sideways, the wheels held at 0
    assert seq.update(FORWARD, [0.0] * 4) == STEERING
    assert seq.setpoints([2.0] * 4) == (SIDEWAYS, [0.0] * 4)
    assert seq.update([1.0] * 4, [0.0] * 4) == STEERING       # not there yet
    assert seq.update([math.pi / 2 - 0.01] * 4, [0.0] * 4) == DRIVING
    assert seq.setpoints([2.0] * 4) == (SIDEWAYS, [2.0] * 4)


def test_new_direction_stops_the_wheels_before_steering(seq):
    drive_to(seq, FORWARD)
    assert seq.phase == DRIVING
    assert seq.request(SIDEWAYS) == STOPPING
    # while stopping the servos stay where they were and the wheels get 0
    assert seq.setpoints([1.0] * 4) == (FORWARD, [0.0] * 4)
    assert seq.update(FORWARD, [0.8, 0.8, 0.8, 0.8]) == STOPPING
    assert seq.update(FORWARD, [0.01, 0.8, 0.01, 0.01]) == STOPPING   # one wheel still rolls
    assert seq.update(FORWARD, [0.01, -0.04, 0.01, 0.0]) == STEERING
    assert seq.setpoints([1.0] * 4) == (SIDEWAYS, [0.0] * 4)
    assert seq.update(SIDEWAYS, [0.0] * 4) == DRIVING
    assert seq.reorienting is False


def test_small_steering_change_is_made_while_driving(seq):
    drive_to(seq, FORWARD)
    nudged = [0.04, 0.04, -0.04, 0.0]
    assert seq.request(nudged) == DRIVING
    assert seq.setpoints([1.0] * 4) == (nudged, [1.0] * 4)


def test_orientation_pose_from_linear_motion(seq):
    drive_to(seq, FORWARD)
    assert seq.request(ROTATE) == STOPPING
    seq.update(FORWARD, [0.0] * 4)
    # left and right are already at 0: only front and rear must reach 90 degrees before driving
    assert seq.update([math.pi / 2, 1.0, 0.0, 0.0], [0.0] * 4) == STEERING
    assert seq.update([math.pi / 2, math.pi / 2 + 0.015, 0.0, 0.0], [0.0] * 4) == DRIVING


def test_preempted_mid_steering_goes_to_the_newest_angles_without_driving(seq):
    drive_to(seq, FORWARD)
    seq.request(SIDEWAYS)
    seq.update(FORWARD, [0.0] * 4)
    assert seq.phase == STEERING
    diagonal = [math.pi / 4] * 4
    assert seq.request(diagonal) == STEERING            # the wheels are still stopped: keep steering
    assert seq.setpoints([1.0] * 4) == (diagonal, [0.0] * 4)
    assert seq.update(SIDEWAYS, [0.0] * 4) == STEERING   # reaching the old angles does not count
    assert seq.update(diagonal, [0.0] * 4) == DRIVING


def test_a_servo_passing_through_its_target_is_not_steered(seq):
    seq.request(SIDEWAYS)
    seq.update(FORWARD, [0.0] * 4)
    assert seq.phase == STEERING
    # at the target, but still commanded past it (a servo that lagged its command swings on)
    past = [math.pi / 2] * 3 + [math.pi / 2 - 0.2]
    assert seq.update(SIDEWAYS, [0.0] * 4, 0.01, commanded_steering=past) == STEERING
    assert seq.setpoints([1.0] * 4) == (SIDEWAYS, [0.0] * 4)
    assert seq.update(SIDEWAYS, [0.0] * 4, 0.01, commanded_steering=SIDEWAYS) == DRIVING


def test_preempted_while_stopping_keeps_holding_the_old_angles(seq):
    drive_to(seq, FORWARD)
    seq.request(SIDEWAYS)
    assert seq.request([math.pi / 4] * 4) == STOPPING
    assert seq.setpoints([1.0] * 4) == (FORWARD, [0.0] * 4)


def test_back_to_the_same_angles_while_stopping_still_completes_the_stop(seq):
    drive_to(seq, FORWARD)
    seq.request(SIDEWAYS)
    assert seq.request(FORWARD) == STOPPING
    assert seq.update(FORWARD, [0.0] * 4) == DRIVING    # stopped, and already steered


def test_first_goal_holds_the_measured_angles_while_wheels_stop(seq):
    seq.request(SIDEWAYS)
    assert seq.update([0.3] * 4, [0.5] * 4) == STOPPING
    assert seq.setpoints([1.0] * 4) == ([0.3] * 4, [0.0] * 4)


def test_setpoints_need_a_request(seq):
    with pytest.raises(RuntimeError):
        seq.setpoints([0.0] * 4)


@pytest.mark.parametrize('args', [(0.0, 0.02, 0.05), (0.05, -0.02, 0.05), (0.05, 0.02, 0.0)])
def test_bad_construction(args):
    with pytest.raises(ValueError):
        StopSteerDrive(*args)


def test_request_needs_four_angles(seq):
    with pytest.raises(ValueError):
        seq.request([0.0] * 3)


def test_a_wheel_that_keeps_turning_is_taken_as_stopped_after_the_timeout():
    seq = StopSteerDrive(stop_speed=0.05, steer_tolerance=0.02, resteer_threshold=0.05, stop_timeout=1.0)
    drive_to(seq, FORWARD)
    seq.request(SIDEWAYS)
    spinning = [0.0, 0.0, 0.15, 0.0]          # a free-spinning wheel, commanded 0
    for _ in range(9):
        assert seq.update(FORWARD, spinning, 0.1) == STOPPING
    assert seq.update(FORWARD, spinning, 0.1) == STEERING
    assert seq.stop_timed_out
    # the next stop starts its own count, and ends on the encoders when they read still
    seq.update(SIDEWAYS, [0.0] * 4, 0.1)
    seq.request(FORWARD)
    assert seq.update(SIDEWAYS, [0.0] * 4, 0.01) == STEERING and not seq.stop_timed_out


def test_no_timeout_by_default(seq):
    drive_to(seq, FORWARD)
    seq.request(SIDEWAYS)
    assert seq.update(FORWARD, [0.0, 0.0, 0.15, 0.0], 1000.0) == STOPPING


def test_reset_forgets_the_old_world(seq):
    drive_to(seq, SIDEWAYS)
    assert seq.phase == DRIVING
    seq.reset()   # e.g. a simulator restart: the servos are back at 0
    assert (seq.phase, seq.target, seq.held) == (STOPPING, None, None)
    assert seq.request(SIDEWAYS) == STOPPING          # not "already driving there"
    assert seq.update(FORWARD, [0.0] * 4) == STEERING
    assert seq.setpoints([2.0] * 4) == (SIDEWAYS, [0.0] * 4)
