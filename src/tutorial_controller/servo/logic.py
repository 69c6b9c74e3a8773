"""Pure decisions of the servo action server (no rospy): whether a goal can be run, and
what command leaves the actuator safe (the JointState reader is ``joint_state``, the settle check
``settle``). ``servo.server`` wires them to ROS.
"""
import math

COMMAND_MODES = ('velocity', 'position')


def goal_problem(setpoint, position_limits):
    """Why a goal's setpoint cannot be run, or None when it can."""
    if not math.isfinite(setpoint):
        return 'goal position %r is not a finite number' % setpoint
    low, high = position_limits
    if not low <= setpoint <= high:
        return 'goal position %.6g rad is outside ~position_limits [%.6g, %.6g]' % (setpoint, low, high)
    return None


def safe_command(command_mode, measurement):
    """The command that leaves the servo at rest: zero speed, or hold the measured angle."""
    if command_mode == 'velocity':
        return 0.0
    if command_mode == 'position':
        if measurement is None:
            return None   # no angle to hold: publish nothing rather than drive the servo to 0
        return measurement
    raise ValueError('command_mode must be one of %s' % ', '.join(COMMAND_MODES))
