"""The chapter's incremental fuzzy servo law (tutorial2_controller's FuzzyServer), pure Python, no rospy.

Each control step: ``e = setpoint - measurement``, ``ce = e - e_prev`` (change of error per step, not per
second, as the original), ``out = fuzzy(e, ce)``, ``u += out * gain`` (gain 1/90), ``u`` clamped to the
limits ([-pi, pi]); ``u`` is the servo's target angle. It implements the control-law interface of
``tutorial_controller.pid`` (``reset(measurement)``, ``update(setpoint, measurement, dt) -> command``) so
``ros1.servo.server.ServoActionServer`` runs it unchanged.

``reset`` starts ``u`` at the measured angle (the servo holds where it is: no bump when a goal starts or
the server takes over again) and forgets ``e_prev``, so the first step of a goal has ``ce = 0`` rather than
a kick from the setpoint step. A step with ``dt <= 0`` (ROS time did not advance) changes nothing.
"""
import math

from tutorial_controller.params import ordered_limits


class IncrementalFuzzyLaw(object):
    """``u += gain * fuzzy(e, e - e_prev)``, clamped; ``controller`` is a compiled two-input controller."""

    def __init__(self, controller, gain=None, limits=None):
        definition = controller.definition
        if controller.input_count != 2:
            raise ValueError('the incremental law needs a two-input (e, ce) controller, %r has %d'
                             % (definition.name, controller.input_count))
        if len(definition.outputs) != 1:
            raise ValueError('the incremental law needs one output, %r has %d (%s)' % (
                definition.name, len(definition.outputs), ', '.join(v.name for v in definition.outputs)))
        if not math.isfinite(definition.default):
            raise ValueError('the incremental law needs a finite output default, %r has default %r (set '
                             '"default:" of output %s)' % (definition.name, definition.default, definition.output.name))
        if getattr(controller, 'stateful', False):   # a general engine: one per law, as fuzzylite's engine
            controller = controller.fresh()
        self.controller = controller
        self.gain = float(definition.law_gain if gain is None else gain)
        low, high = definition.law_limits if limits is None else limits
        if not math.isfinite(self.gain):
            raise ValueError('gain must be finite, got %r' % (gain,))
        ordered_limits(low, high)
        self.output_min, self.output_max = float(low), float(high)
        self.u = 0.0 if low <= 0.0 <= high else low
        self.previous_error = None
        self.last_change = 0.0    # ce of the last step
        self.last_output = 0.0    # the fuzzy output of the last step, before the gain

    def reset(self, measurement):
        self.u = min(max(float(measurement), self.output_min), self.output_max)
        self.previous_error = None
        if getattr(self.controller, 'stateful', False):
            self.controller.reset()   # lock-previous values belong to the last goal

    def update(self, setpoint, measurement, dt):
        error = setpoint - measurement
        if not dt > 0:
            if self.previous_error is None:
                self.previous_error = error
            return self.u
        change = 0.0 if self.previous_error is None else error - self.previous_error
        self.previous_error = error
        out = self.controller.evaluate(error, change)
        self.last_change, self.last_output = change, out
        if out == out:   # a general engine's defuzzifier can give NaN (0/0): hold rather than poison u
            self.u = min(max(self.u + out * self.gain, self.output_min), self.output_max)
        return self.u
