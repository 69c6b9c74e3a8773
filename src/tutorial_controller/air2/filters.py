"""Filters for noisy feedback (the chapter's IMU theta_dot is very noisy even after filtering). Pure, no rospy."""
import math


class LowPass(object):
    """First-order low-pass filter y' = (x - y) / time_constant, discretised exactly for any step dt.

    The first sample initialises the output, so there is no start-up transient from zero. A non-finite
    sample is rejected (returns None and leaves the state alone) rather than poisoning the output forever.
    """

    def __init__(self, time_constant):
        if not (math.isfinite(time_constant) and time_constant > 0):
            raise ValueError('time_constant must be finite and > 0, got %r' % (time_constant,))
        self.time_constant = float(time_constant)
        self.value = None

    def reset(self):
        self.value = None

    def update(self, sample, dt):
        sample = float(sample)
        if not math.isfinite(sample) or not dt >= 0:
            return None
        if self.value is None:
            self.value = sample
        else:
            self.value += (1.0 - math.exp(-dt / self.time_constant)) * (sample - self.value)
        return self.value
