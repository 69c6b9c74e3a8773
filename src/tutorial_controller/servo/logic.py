"""Pure decisions of the servo action server (no rospy): which inputs to trust, when a goal is done,
what command leaves the actuator safe. ``servo_server`` wires them to ROS.
"""
import math

COMMAND_MODES = ('velocity', 'position')


def goal_problem(setpoint, position_limits):
    """Why a goal's setpoint cannot be run, or None when it can."""
    if not math.isfinite(setpoint):
        return 'goal position %r is not a finite number' % setpoint
    low, high = position_limits
    if not low <= setpoint <= high:
        return 'goal position %.4f rad is outside ~position_limits [%.4f, %.4f]' % (setpoint, low, high)
    return None


def read_joint(names, positions, joint_name):
    """The position of ``joint_name`` in a JointState's name/position lists.

    Returns (position, None), or (None, reason) for a message that must be ignored: the joint is not
    named, it has no position, or the position is not finite.
    """
    try:
        index = list(names).index(joint_name)
    except ValueError:
        return None, 'JointState without joint %r (names: %s): ignored' % (joint_name, list(names))
    if index >= len(positions):
        return None, 'JointState names %r but carries %d positions: ignored' % (joint_name, len(positions))
    position = positions[index]
    if not math.isfinite(position):
        return None, 'JointState position of %r is %r: ignored' % (joint_name, position)
    return position, None


def safe_command(command_mode, measurement):
    """The command that leaves the servo at rest: zero speed, or hold the measured angle."""
    if command_mode == 'velocity':
        return 0.0
    if command_mode == 'position':
        if measurement is None:
            return None   # no angle to hold: publish nothing rather than drive the servo to 0
        return measurement
    raise ValueError('command_mode must be one of %s' % ', '.join(COMMAND_MODES))


class SettleCheck(object):
    """Opt-in success: the error stays within ``tolerance`` for ``settle_time`` seconds.

    ``tolerance`` 0 disables it: the goal runs until preempted, as the chapter's does.
    """

    def __init__(self, tolerance, settle_time):
        self.tolerance, self.settle_time = tolerance, settle_time
        self.inside_since = None

    def reset(self):
        self.inside_since = None

    def settled(self, error, now):
        """``now`` in seconds; True once the error has been within tolerance for settle_time."""
        if self.tolerance <= 0:
            return False
        if abs(error) > self.tolerance:
            self.inside_since = None
            return False
        if self.inside_since is None or now < self.inside_since:   # entered, or time jumped back
            self.inside_since = now
        return now - self.inside_since >= self.settle_time
