"""The chapter's PID law (ControllerServer::PIDController), pure Python, no rospy.

Control-law interface (shared with the fuzzy law, called by ``servo.control.ServoControl``):

``law.reset(measurement)``
    A goal starts, or the server takes over again (after a ROS time jump). Re-arms the time step so
    the next ``update`` starts fresh; the integral carries over, as in the chapter, whose
    ``Initialize`` runs once in the constructor and never between goals.
``law.restart()`` (optional)
    A simulator restart (ROS time jumped back): the integral and the last error start from zero, as
    at construction; the chapter's carry-over across ordinary goals stays.
``law.update(setpoint, measurement, dt) -> command``
    One control step, ``dt`` in seconds of ROS time since the previous step. ``dt <= 0`` (the first
    step of a goal, or time that did not advance) neither integrates nor differentiates: the result
    is the proportional plus the present integral term, never a division by zero.

The law knows nothing of the actuator's command mode; the server owns the safe command.

Chapter equations (Eq. 1 and PIDController): ``e = r - y``, ``errSum += e*dt`` clamped to the
output limits (the chapter clamps errSum itself, not ki*errSum), ``dErr = (e - lastError)/dt``,
``u = kp*e + ki*errSum + kd*dErr`` clamped to the output limits.

Options beyond the chapter:

- ``anti_windup``: ``'clamp'`` (chapter), ``'back_calculation'`` (the integral tracks the saturated
  output with gain ``tracking_gain`` 1/s, no clamp), ``'conditional'`` (the integral holds while
  the output is saturated and the error would drive it further into saturation).
- ``derivative_on``: ``'error'`` (chapter; a setpoint step kicks the output) or ``'measurement'``
  (``-dy/dt``: no derivative kick).
- ``derivative_filter``: time constant (s) of a first-order low-pass on the derivative; 0 = none.
- ``gain_transfer_time``: time constant (s) over which a gain change's step of the output fades in (see
  ``set_gains``); 0 = the output steps to the new gains at once.
"""
import math

from tutorial_controller.params import ordered_limits

ANTI_WINDUP_MODES = ('clamp', 'back_calculation', 'conditional')
DERIVATIVE_SOURCES = ('error', 'measurement')


def clamp(value, low, high):
    return min(max(value, low), high)


# The chapter's gains (section 4): the defaults of PidLaw, of TutorialServer's ~kp/~ki/~kd and (checked by
# test/unit/test_param_sources.py) of cfg/Pid.cfg.
CHAPTER_GAINS = {'kp': 1.5, 'ki': 0.1, 'kd': 0.0}


class PidLaw(object):
    """The chapter's PID with opt-in anti-windup, derivative source and derivative filter."""

    def __init__(self, kp=CHAPTER_GAINS['kp'], ki=CHAPTER_GAINS['ki'], kd=CHAPTER_GAINS['kd'],
                 output_min=-math.pi, output_max=math.pi,
                 anti_windup='clamp', derivative_on='error', derivative_filter=0.0, tracking_gain=1.0,
                 gain_transfer_time=0.5):
        ordered_limits(output_min, output_max)
        if anti_windup not in ANTI_WINDUP_MODES:
            raise ValueError('anti_windup must be one of %s' % ', '.join(ANTI_WINDUP_MODES))
        if derivative_on not in DERIVATIVE_SOURCES:
            raise ValueError('derivative_on must be one of %s' % ', '.join(DERIVATIVE_SOURCES))
        if derivative_filter < 0 or tracking_gain < 0:
            raise ValueError('derivative_filter and tracking_gain must be >= 0')
        if not 0 <= gain_transfer_time < math.inf:
            raise ValueError('gain_transfer_time must be finite and >= 0, got %r' % (gain_transfer_time,))
        self.kp, self.ki, self.kd = float(kp), float(ki), float(kd)
        self.output_min, self.output_max = float(output_min), float(output_max)
        self.anti_windup = anti_windup
        self.derivative_on = derivative_on
        self.derivative_filter = float(derivative_filter)
        self.tracking_gain = float(tracking_gain)
        self.gain_transfer_time = float(gain_transfer_time)
        # The chapter's Initialize: lastError = 0, errSum = 0.
        self.err_sum = 0.0
        self.last_error = 0.0
        self.last_measurement = None
        self.derivative = 0.0   # the (filtered) derivative used in the last output
        self.last_error_for_gains = None   # error of the last step, for bumpless gain changes
        self.transfer = 0.0   # the part of the output a gain change still holds at the old gains' value

    def reset(self, measurement):
        """Starts a goal: the next step differentiates from here; the integral and a gain change's fading
        transfer carry over (the command is continuous across a goal switch but for kp times the step of
        the error)."""
        self.last_measurement = measurement
        self.derivative = 0.0

    def restart(self):
        """A new world (a simulator restart, not an ordinary goal): the chapter's Initialize again, the
        integral and the last error start from zero; the gains and options stay."""
        self.err_sum = 0.0
        self.last_error = 0.0
        self.last_measurement = None
        self.derivative = 0.0
        self.last_error_for_gains = None
        self.transfer = 0.0

    def _terms(self, error, err_sum, derivative):
        return self.kp * error + self.ki * err_sum + self.kd * derivative

    def _output(self, error, err_sum, derivative):
        return self._terms(error, err_sum, derivative) + self.transfer

    def update(self, setpoint, measurement, dt):
        error = setpoint - measurement
        if not dt > 0:
            # Chapter's first step of a goal has dt ~ 0: (e - lastError)/0. Hold the state instead.
            self.last_error_for_gains = error
            return clamp(self._output(error, self.err_sum, self.derivative), self.output_min, self.output_max)

        if self.derivative_on == 'error':
            raw_derivative = (error - self.last_error) / dt
        elif self.last_measurement is None:
            raw_derivative = 0.0
        else:
            raw_derivative = -(measurement - self.last_measurement) / dt
        if self.derivative_filter > 0:
            self.derivative += dt / (self.derivative_filter + dt) * (raw_derivative - self.derivative)
        else:
            self.derivative = raw_derivative
        if self.transfer:
            self.transfer *= math.exp(-dt / self.gain_transfer_time)

        err_sum = self.err_sum + error * dt
        if self.anti_windup == 'clamp':
            err_sum = clamp(err_sum, self.output_min, self.output_max)
        raw = self._output(error, err_sum, self.derivative)
        output = clamp(raw, self.output_min, self.output_max)
        if self.anti_windup == 'conditional' and raw != output and (raw > output) == (error > 0):
            # Saturated and the error pushes further out: do not integrate this step.
            err_sum = self.err_sum
            output = clamp(self._output(error, err_sum, self.derivative), self.output_min, self.output_max)
        elif self.anti_windup == 'back_calculation' and self.ki > 0:
            err_sum += self.tracking_gain * (output - raw) / self.ki * dt

        self.err_sum = err_sum
        self.last_error = error
        self.last_measurement = measurement
        self.last_error_for_gains = error
        return output

    def set_gains(self, kp, ki, kd):
        """Changes the gains without a bump: the output at the last error stays what it was, and the step
        the new gains make fades in over ``gain_transfer_time`` (exponentially, over the steps that follow).

        The integral is left alone. Absorbing the step into it (errSum += (old - new terms) / ki) would
        leave it holding an offset that only the integral itself unwinds: with the chapter's ki 0.1, kp
        1.5 -> 2.25 at an error of 0.3 rad moves errSum by 2.25 (to its clamp at larger errors), an
        integral term of 0.23 that the new P term cancels only with the servo 0.1 rad off its goal, for a
        time of the order of kp / ki = 22 s. The fading transfer is gone after a few time constants,
        whatever ki is (0 included), and the law is then exactly the new gains' on the same errSum.
        """
        kp, ki, kd = float(kp), float(ki), float(kd)
        if min(kp, ki, kd) < 0 or not all(math.isfinite(g) for g in (kp, ki, kd)):
            raise ValueError('gains must be finite and >= 0, got kp=%r ki=%r kd=%r' % (kp, ki, kd))
        error = self.last_error_for_gains
        held = None
        if error is not None and self.gain_transfer_time > 0:
            held = clamp(self._output(error, self.err_sum, self.derivative), self.output_min, self.output_max)
        self.kp, self.ki, self.kd = kp, ki, kd
        self.transfer = 0.0 if held is None else held - self._terms(error, self.err_sum, self.derivative)
