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


class SampleClock(object):
    """The time step between samples for a filter: from their stamps while those are set and increasing,
    else from their reception times (a zero stamp, a repeated or out-of-order one must neither freeze
    nor break the filter). Times are floats (s)."""

    def __init__(self):
        self.reset()

    def reset(self):
        self.stamp = None       # the last sample's stamp if it was above every earlier one, else None
        self.highest = None     # the highest stamp since the start (or the last jump)
        self.received = None

    def step(self, stamp, received):
        """dt (s) since the last sample, 0.0 for the first, or None when the reception time went back (a
        ROS time jump: the caller restarts its filter; this sample becomes the first)."""
        jumped = self.received is not None and received < self.received
        if jumped:
            self.reset()
        last_stamp, last_received = self.stamp, self.received
        # a stamp counts only after a counted one: a step measured by reception is not counted twice
        increasing = stamp > 0 and (self.highest is None or stamp > self.highest)
        self.stamp, self.received = (stamp if increasing else None), received
        if increasing:
            self.highest = stamp
        if jumped:
            return None
        if last_received is None:
            return 0.0
        if increasing and last_stamp is not None:
            return stamp - last_stamp
        return received - last_received
