"""AIR-2's goal control, pure (no middleware): the scheduled fuzzy controllers on the goal lifecycle.

``Air2Control(control, settings, clock)`` wraps ``motion_control.ScheduledFuzzyControl`` (switcher,
stop-steer-drive sequencer, three motion controllers of 8 fuzzy controllers each) in the four hooks of
``control.controller.Controller``. A goal is anything with ``x_dot``, ``y_dot``, ``theta_dot`` (the action's goal
message). The control state (sequencer phase, servo commands) lives on across goals, so a new goal at any
moment, mid-steering included, continues from where the actuators are; a new world (a simulator restart)
starts from its measured steering.

- ``validate``: the switcher's limits (non-finite, beyond ``max_linear_speed``/``max_angular_speed``);
- ``update``: one tick; the outputs are every servo's angle and every wheel's speed (``Air2Output``); the
  feedback (mode, phase, xi_R, set-points) goes out ``feedback_rate`` times a second, at once when the mode
  or phase changes; with ``goal_tolerance`` > 0 the goal succeeds once every commanded component stays
  within that fraction of the feedback for ``settle_time`` while driving (stop: the wheels at rest);
- ``stopping``: the wheels stop (speed 0, which the simulator holds); the servos hold their last commands.
"""
import collections
import math

from tutorial_controller.air2 import motion_control as mc
from tutorial_controller.air2.switcher import STOP, GoalError
from tutorial_controller.control.controller import Controller
from tutorial_controller.control.lifecycle import Outcome, Step
from tutorial_controller.control.readings import Readings, Sensor
from tutorial_controller.control.settle import SettleCheck

SENSORS = ('odom', 'imu', 'joint_states')


class Air2Output(collections.namedtuple('Air2Output', 'steering wheel_speeds')):
    """Servo angles (rad, None: keep the last) and wheel speeds (rad/s), in ``kinematics.WHEELS`` order."""


def relative_error(goal, feedback, scales):
    """The largest error of a commanded component as a fraction of it (0 when nothing is commanded)."""
    worst = 0.0
    for g, f, scale in zip(goal, feedback, scales):
        if abs(g) > scale:
            worst = max(worst, abs(g - f) / abs(g))
    return worst


class Air2Control(Controller):
    failure_text = 'controller failed'

    def __init__(self, control, settings, clock, sensor_names=SENSORS):
        readings = Readings([Sensor(key, '%s received' % name, name) for key, name in zip(SENSORS, sensor_names)])
        Controller.__init__(self, readings, settings['sensor_timeout'], clock)
        self.control = control
        self._settings = settings
        self._feedback_period = 1.0 / settings['feedback_rate'] if settings['feedback_rate'] > 0 else 0.0
        self._last_feedback = None     # (ROS time s, mode, phase) of the last feedback sent
        self._settle = SettleCheck(1.0 if settings['goal_tolerance'] > 0 else 0.0, settings['settle_time'])
        self._scales = (settings['linear_threshold'], settings['linear_threshold'], settings['angular_threshold'])

    def validate(self, goal):
        try:
            self.control.switcher.check(goal.x_dot, goal.y_dot, goal.theta_dot)
        except GoalError as error:
            return str(error)
        return None

    def starting(self, goal, measurement, restarted):
        if restarted:   # wheels driving while the new world's servos re-steer would slip
            self.control.reset()
        self.control.set_goal(goal.x_dot, goal.y_dot, goal.theta_dot)
        self._settle.reset()
        self._last_feedback = None

    def update(self, goal, now, measurement, dt):
        odometry, imu, (steering, rates, wheels) = measurement
        command = self.control.tick(mc.Measurement(odometry, imu, steering, rates, wheels), dt)
        if not all(math.isfinite(v) for v in command.steering + command.wheel_speeds):
            return Step(None, outcome=Outcome.ABORTED, reason='controller produced a non-finite command %r' % (command,))
        output = Air2Output(command.steering, command.wheel_speeds)
        feedback = self._feedback(now, command)
        tolerance = self._settings['goal_tolerance']
        if tolerance > 0:
            if command.mode == STOP:
                error = max(abs(w) for w in wheels) / self._settings['stop_speed']
            else:
                error = relative_error(self.control.goal, command.feedback, self._scales) / tolerance
            if command.phase == 'driving' and self._settle.settled(error, now):
                return Step(output, feedback, Outcome.SUCCEEDED, 'within %.1f %% of the goal for %.3f s' % (
                    100 * tolerance, self._settings['settle_time']))
        return Step(output, feedback)

    def _feedback(self, now, command):
        last = self._last_feedback
        if last is not None and now - last[0] < self._feedback_period and now >= last[0] \
                and (command.mode, command.phase) == last[1:]:
            return None
        self._last_feedback = (now, command.mode, command.phase)
        x_dot, y_dot, theta_dot = command.feedback
        return {'x_dot': x_dot, 'y_dot': y_dot, 'theta_dot': theta_dot, 'mode': command.mode,
                'phase': command.phase, 'steering_angles': command.steering, 'wheel_speeds': command.wheel_speeds}

    def stopping(self):
        self.control.stop()
        return Air2Output(None, (0.0,) * 4)


def twist_problem(twist):
    """Why a Twist cannot become a goal, or None."""
    values = (twist.linear.x, twist.linear.y, twist.linear.z, twist.angular.x, twist.angular.y, twist.angular.z)
    if not all(math.isfinite(v) for v in values):
        return 'cmd_vel %r is not finite' % (values,)
    if any(v != 0.0 for v in (twist.linear.z, twist.angular.x, twist.angular.y)):
        return 'cmd_vel has linear.z/angular.x/angular.y %r: AIR-2 moves only in its tangent plane' % (
            (twist.linear.z, twist.angular.x, twist.angular.y),)
    return None


def feedback_text(fb):
    """The client's feedback line."""
    return 'Got Feedback: xi_R (%.4f, %.4f, %.4f), %s motion, %s' % (fb.x_dot, fb.y_dot, fb.theta_dot, fb.mode, fb.phase)
