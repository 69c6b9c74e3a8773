"""AIR-2's scheduled fuzzy controllers (the chapter's Fig. 21), pure: no rospy.

Three motion controllers - linear, orientation, free - each made of 8 fuzzy controllers: 4 wheel-speed
controllers for the brushless motors and 4 angle controllers for the steering servos. They are e/ce
controllers built with the package's fuzzy engine (``tutorial_controller.fuzzy``) from the YAML
definitions config/fuzzy/air2_wheel_speed.yaml and air2_steering.yaml, with the incremental law
``u += gain * out`` clamped to the law's limits.

Feedback, as in the chapter:

* linear motion: the body's linear velocities x_dot_R, y_dot_R (odometry from the encoders);
* orientation motion: theta_dot_R of the IMU, low-pass filtered by the caller (``filters.LowPass``);
* free motion: the linear velocities and the steering rates beta_dot_R (the steering controllers' change
  of error); its theta_dot comes from the same encoder odometry. Not from the IMU: with the steering
  fixed (side-slip constraint), the only wheel-speed change that keeps the four wheels kinematically
  consistent is a common scale of xi; an IMU correction of theta_dot alone is not one, so the wheels
  would fight and slip (the ground truth with each feedback: docs/benchmarks.md).

Each wheel-speed controller sees its own wheel's share of the body-velocity error: the error of the
feedback components, mapped through the kinematics onto the wheel's rolling direction. Its output corrects
the inverse-kinematics feed-forward. The steering controllers use e = wanted - measured angle and
ce = -beta_dot * dt (the change of e per step at a fixed target). The switcher picks the controller, the
stop-steer-drive sequencer decides what the actuators may do (``switcher``, ``sequencer``).

``ScheduledFuzzyControl.tick`` is the whole per-step computation of the server (and of the bench).
"""
import collections
import math

from tutorial_controller.air2 import sequencer as seq
from tutorial_controller.air2.switcher import FREE, LINEAR, ORIENTATION, STOP
from tutorial_controller.fuzzy import compile_definition
from tutorial_controller.fuzzy import load_definition
from tutorial_controller.fuzzy.law import IncrementalFuzzyLaw

MOTION_MODES = (LINEAR, ORIENTATION, FREE)
# Which components of xi = (x_dot, y_dot, theta_dot) each motion controller closes its loop on.
FEEDBACK_AXES = {
    LINEAR: (True, True, False),
    ORIENTATION: (False, False, True),
    FREE: (True, True, True),
}

Measurement = collections.namedtuple('Measurement', [
    'odometry',          # (x_dot, y_dot, theta_dot) from the encoders, body frame
    'imu_theta_dot',     # filtered theta_dot of the IMU, rad/s
    'steering',          # 4 measured steering angles, rad
    'steering_rates',    # 4 measured steering rates, rad/s
    'wheel_speeds',      # 4 measured wheel speeds, rad/s
])

Command = collections.namedtuple('Command', [
    'steering',          # 4 steering angle commands, rad
    'wheel_speeds',      # 4 wheel speed commands, rad/s
    'mode', 'phase',
    'feedback',          # the xi_R the active controller closed its loop on (unused axes: the odometry's)
])


def load_compiled(path):
    """The compiled evaluator of a fuzzy definition file (.yaml or .fll): cached, stateless and shareable
    on the fast path; a general FLL engine is stateful, and each law takes its own copy of it."""
    return compile_definition(load_definition(path))


class RateDampedFuzzyLaw(IncrementalFuzzyLaw):
    """The incremental law with ce given by the caller: the steering servos take it from the encoder's
    steering rate (-beta_dot * dt) rather than from differencing angles sampled slower than the loop."""

    def step(self, error, change):
        out = self.controller.evaluate(error, change)
        self.last_change, self.last_output = change, out
        self.u = min(max(self.u + out * self.gain, self.output_min), self.output_max)
        return self.u


def _rolling_speeds(kinematics, xi, steering):
    """Each wheel's speed (rad/s) that the body velocity ``xi`` implies along the wheel's steering angle."""
    radius = kinematics.wheel_radius
    return [(vx * math.cos(b) + vy * math.sin(b)) / radius
            for (vx, vy), b in zip(kinematics.contact_velocities(*xi), steering)]


class MotionController(object):
    """One of the three motion controllers: 4 wheel-speed and 4 steering fuzzy controllers."""

    def __init__(self, mode, kinematics, wheel_fuzzy, steering_fuzzy, wheel_gain=None, steering_gain=None):
        """``wheel_fuzzy``/``steering_fuzzy``: compiled controllers (``load_compiled``); a gain given here
        replaces the definition's law gain (the same shape serves every mode, with its own gain)."""
        if mode not in FEEDBACK_AXES:
            raise ValueError('mode must be one of %s, got %r' % (', '.join(MOTION_MODES), mode))
        self.mode = mode
        self.axes = FEEDBACK_AXES[mode]
        self.kinematics = kinematics
        # wheels: corrections of the feed-forward speed, starting at 0; servos: absolute angle commands
        self.wheels = [IncrementalFuzzyLaw(wheel_fuzzy, wheel_gain) for _ in range(4)]
        self.steering = [RateDampedFuzzyLaw(steering_fuzzy, steering_gain) for _ in range(4)]

    @property
    def controllers(self):
        return self.wheels + self.steering

    def feedback(self, measurement):
        """The xi_R this controller closes its loop on (its unused axes filled with the odometry's)."""
        x_dot, y_dot, theta_dot = measurement.odometry
        if self.mode == ORIENTATION:
            theta_dot = measurement.imu_theta_dot
        return (x_dot, y_dot, theta_dot)

    def take_over(self, steering_commands):
        """Bumpless switch to this controller: servos continue from their last commands, no correction."""
        for controller, command in zip(self.steering, steering_commands):
            controller.reset(command)
        for controller in self.wheels:
            controller.reset(0.0)

    def reset_wheels(self):
        for controller in self.wheels:
            controller.reset(0.0)

    def steer(self, targets, measurement, dt):
        """Steering commands toward ``targets`` (rad) with the steering-rate damping. A step of no time
        (a goal's first, taken at once) keeps the commands: with ce = -rate * 0 it would be undamped."""
        if not dt > 0:
            return [c.u for c in self.steering]
        return [c.step(target - angle, -rate * dt) for c, target, angle, rate in
                zip(self.steering, targets, measurement.steering, measurement.steering_rates)]

    def drive(self, goal, feed_forward, measurement, dt):
        """Wheel commands: the feed-forward speeds plus each wheel's fuzzy correction (rad/s)."""
        if self.mode == FREE:
            return self._drive_scaled(goal, feed_forward, measurement, dt)
        used = [g if on else 0.0 for g, on in zip(goal, self.axes)]
        fed_back = [f if on else 0.0 for f, on in zip(self.feedback(measurement), self.axes)]
        wanted = _rolling_speeds(self.kinematics, used, measurement.steering)
        obtained = _rolling_speeds(self.kinematics, fed_back, measurement.steering)
        return [ff + c.update(w, o, dt) for c, ff, w, o in zip(self.wheels, feed_forward, wanted, obtained)]

    def _drive_scaled(self, goal, feed_forward, measurement, dt):
        """Free motion: with the steering fixed, the wheel speeds stay kinematically consistent (no
        wheel fights the others and slips) only when all four change by one factor. So each wheel
        controller works on the same error - the body-velocity error's component along the goal, as a
        fraction of it, in rad/s of the fastest wheel - and scales its wheel's feed-forward by the
        common correction. (In linear and orientation motion the wheels' own shares of the error are
        already one value, up to the sign of a reversed wheel.)"""
        span2 = self.kinematics.half_span ** 2   # theta_dot weighted as the rim speed it makes
        weights = (1.0, 1.0, span2)
        norm = sum(w * g * g for w, g in zip(weights, goal))
        reference = max(abs(ff) for ff in feed_forward)
        if norm <= 0.0 or reference <= 0.0:
            return list(feed_forward)
        fed_back = self.feedback(measurement)
        scale = sum(w * g * f for w, g, f in zip(weights, goal, fed_back)) / norm   # 1 when on target
        commands = []
        for controller, ff in zip(self.wheels, feed_forward):
            correction = controller.update(reference, scale * reference, dt)
            commands.append(ff * (1.0 + correction / reference))
        return commands


class ScheduledFuzzyControl(object):
    """Switcher + sequencer + the three motion controllers: one ``tick`` per control step."""

    def __init__(self, kinematics, switcher, sequencer, controllers, max_wheel_speed):
        """``controllers``: mode -> MotionController for linear, orientation and free."""
        missing = set(MOTION_MODES) - set(controllers)
        if missing:
            raise ValueError('missing motion controllers: %s' % ', '.join(sorted(missing)))
        if not max_wheel_speed > 0:
            raise ValueError('max_wheel_speed must be > 0, got %r' % (max_wheel_speed,))
        self.kinematics = kinematics
        self.switcher = switcher
        self.sequencer = sequencer
        self.controllers = controllers
        self.max_wheel_speed = float(max_wheel_speed)
        self.reset()

    def reset(self):
        """Back to the state before any goal (a new world, e.g. after a simulator restart): no goal, no
        controller in charge (the next one takes over from the measured steering), sequencer reset."""
        self.sequencer.reset()
        self.goal = None
        self.mode = STOP
        self.active = None             # the MotionController in charge (the last moving mode in stop)
        self._feed_forward = [0.0] * 4
        self._steering_commands = None
        self._new_goal = False

    def set_goal(self, x_dot, y_dot, theta_dot):
        """Accepts a goal and returns its mode; raises switcher.GoalError (goal unchanged) when it is bad."""
        mode = self.switcher.select(x_dot, y_dot, theta_dot)
        self.goal = (float(x_dot), float(y_dot), float(theta_dot))
        self.mode = mode
        self._new_goal = True
        return mode

    def stop(self):
        """No goal: the next ticks stop the wheels and hold the steering."""
        self.goal = (0.0, 0.0, 0.0)
        self.mode = STOP
        self._new_goal = True

    def _plan(self, measurement):
        """On a new goal: the steering angles and feed-forward wheel speeds it needs, and its controller."""
        current = self.sequencer.target if self.sequencer.target is not None else measurement.steering
        if self.mode == STOP:
            steering, speeds = list(current), [0.0] * 4
        else:
            axes = FEEDBACK_AXES[self.mode]
            # a component below the switcher's threshold is not commanded in this mode
            used = [g if on else 0.0 for g, on in zip(self.goal, axes)]
            steering, speeds = self.kinematics.inverse(*used, current_steering=current)
            steering, speeds = [float(v) for v in steering], [float(v) for v in speeds]
            controller = self.controllers[self.mode]
            if controller is not self.active:
                controller.take_over(self._steering_commands or measurement.steering)
                self.active = controller
        self._feed_forward = speeds
        self.sequencer.request(steering)

    def tick(self, measurement, dt):
        """One control step from the latest measurement; ``dt`` (s) since the last step. Returns a Command."""
        if self.goal is None:
            self.stop()
        if self._new_goal:
            self._plan(measurement)
            self._new_goal = False
        phase = self.sequencer.update(measurement.steering, measurement.wheel_speeds, dt, self._steering_commands)
        targets, speeds = self.sequencer.setpoints(self._feed_forward)
        controller = self.active
        if controller is None:   # nothing has moved yet: hold the servos, wheels at 0
            steering = list(targets)
            wheels = [0.0] * 4
            feedback = tuple(measurement.odometry)
        else:
            steering = controller.steer(targets, measurement, dt)
            if phase == seq.DRIVING and self.mode != STOP:
                wheels = controller.drive(self.goal, speeds, measurement, dt)
            else:
                controller.reset_wheels()
                wheels = [0.0] * 4
            feedback = controller.feedback(measurement)
        limit = self.max_wheel_speed
        wheels = [min(max(w, -limit), limit) for w in wheels]
        self._steering_commands = steering
        return Command(steering, wheels, self.mode, phase, feedback)

    @property
    def all_controllers(self):
        """The 24 fuzzy controllers (8 per motion controller)."""
        return [c for mode in MOTION_MODES for c in self.controllers[mode].controllers]


def build(kinematics, switcher, sequencer, wheel_definition, steering_definition, gains, max_wheel_speed):
    """A ScheduledFuzzyControl from the two YAML definitions; ``gains``: mode -> {'wheel': g, 'steering': g}
    (a missing entry keeps the definition's law gain)."""
    wheel_fuzzy = load_compiled(wheel_definition)
    steering_fuzzy = load_compiled(steering_definition)
    controllers = {}
    for mode in MOTION_MODES:
        mode_gains = gains.get(mode, {})
        controllers[mode] = MotionController(mode, kinematics, wheel_fuzzy, steering_fuzzy,
                                             mode_gains.get('wheel'), mode_gains.get('steering'))
    return ScheduledFuzzyControl(kinematics, switcher, sequencer, controllers, max_wheel_speed)
