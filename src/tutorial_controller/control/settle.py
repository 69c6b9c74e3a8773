"""Opt-in goal success, pure: the error stays within a tolerance for a settle time."""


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
