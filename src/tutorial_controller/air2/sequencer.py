"""The stop-steer-drive sequence that the side-slip constraint imposes on AIR-2.

Pure (no rospy). A magnetic wheel pressed on the tank cannot be re-oriented while it rolls, so when a goal
needs other steering angles the wheels are stopped first, then steered, and only then driven (the delay the
chapter sees in free motion). A small change of steering (below ``resteer_threshold``) is made while driving,
so that a slightly different goal in the same direction does not stop the robot.

Phases: ``stopping`` (wheel set-points 0, steering held where it was), ``steering`` (wheel set-points 0,
steering toward the new angles), ``driving`` (the new angles and the wheel speeds of the goal).

``stop_timeout``: a wheel whose encoder still reads a speed after the wheels have been commanded to 0 for
this long is taken as stopped (``stop_timed_out`` tells), so that one creeping or free-spinning wheel
(e.g. lifted off the surface) cannot hold the robot in ``stopping`` for ever. 0 disables it.
"""
STOPPING, STEERING, DRIVING = 'stopping', 'steering', 'driving'
PHASES = (STOPPING, STEERING, DRIVING)


class StopSteerDrive(object):
    """Per-tick state machine; wheel order front, rear, left, right everywhere.

    ``stop_speed``: a wheel counts as stopped below this speed (rad/s).
    ``steer_tolerance``: a wheel counts as steered when its servo, and the angle it is commanded to, are
    both within this angle of the target (rad): a servo still commanded elsewhere is only passing through
    (a servo that lagged its command, e.g. scrubbing on the tank, has a command far ahead of it).
    ``resteer_threshold``: a steering change up to this angle (rad) is made while driving.
    """

    def __init__(self, stop_speed, steer_tolerance, resteer_threshold, stop_timeout=0.0):
        for name, value in (('stop_speed', stop_speed), ('steer_tolerance', steer_tolerance),
                            ('resteer_threshold', resteer_threshold)):
            if not value > 0:
                raise ValueError('%s must be > 0, got %r' % (name, value))
        if not stop_timeout >= 0:
            raise ValueError('stop_timeout must be >= 0, got %r' % (stop_timeout,))
        self.stop_timeout = float(stop_timeout)
        self.stop_speed = float(stop_speed)
        self.steer_tolerance = float(steer_tolerance)
        self.resteer_threshold = float(resteer_threshold)
        self.reset()

    def reset(self):
        """Back to the state before any goal (a new world, e.g. after a simulator restart)."""
        self.stopping_for = 0.0      # s spent in the present stopping phase
        self.stop_timed_out = False  # the last stop ended by the timeout, not by the encoders
        self.phase = STOPPING
        self.target = None   # steering angles the current goal needs
        self.held = None     # steering angles commanded while the wheels stop

    def request(self, steering):
        """A goal needs these steering angles (4 floats, rad). Returns the phase it leaves the sequence in."""
        steering = [float(a) for a in steering]
        if len(steering) != 4:
            raise ValueError('need 4 steering angles, got %d' % len(steering))
        if self.target is not None and self.phase == DRIVING and \
                max(abs(a - b) for a, b in zip(steering, self.target)) <= self.resteer_threshold:
            self.target = steering
            return self.phase
        if self.phase == DRIVING or self.held is None:
            # Keep the servos where they were told to be until the wheels have stopped.
            self.held = self.target
            self.phase = STOPPING
            self.stopping_for = 0.0
        self.target = steering
        return self.phase

    def update(self, measured_steering, measured_wheel_speeds, dt=0.0, commanded_steering=None):
        """Advances the phase from the encoders (angles in rad, speeds in rad/s), ``dt`` s after the last
        update, and the angles the servos are commanded to now (None: nothing commanded yet). Returns the
        phase."""
        if self.target is None:
            return self.phase
        if self.held is None:
            self.held = [float(a) for a in measured_steering]
        if self.phase == STOPPING:
            self.stopping_for += dt
            still = all(abs(w) <= self.stop_speed for w in measured_wheel_speeds)
            timed_out = 0 < self.stop_timeout <= self.stopping_for + 1e-9   # summed steps round down
            if still or timed_out:
                self.stop_timed_out = not still
                self.phase = STEERING
        if self.phase == STEERING and self._steered(measured_steering) and \
                (commanded_steering is None or self._steered(commanded_steering)):
            self.phase = DRIVING
            self.held = None
        return self.phase

    def _steered(self, angles):
        return all(abs(a - t) <= self.steer_tolerance for a, t in zip(angles, self.target))

    def setpoints(self, wheel_speeds):
        """The (steering angles, wheel speeds) the actuators may have now, given the goal's wheel speeds."""
        if self.target is None:
            raise RuntimeError('no steering target requested yet')
        if self.phase == DRIVING:
            return list(self.target), [float(w) for w in wheel_speeds]
        steering = self.held if self.phase == STOPPING and self.held is not None else self.target
        return list(steering), [0.0] * 4

    @property
    def reorienting(self):
        return self.phase != DRIVING
