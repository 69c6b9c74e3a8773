"""A robot-side command watchdog counted in simulation steps (no rospy, no clock of its own).

``CommandWatchdog(timeout_steps)``: ``commanded(step)`` on each accepted command; ``expired(step)`` is True
once, on the first step at which the latest command is more than ``timeout_steps`` old (the caller then
applies the safe command and warns once); it re-arms with the next command. Before any command nothing
expires (the actuator starts safe). ``timeout_steps`` 0: never. It also keeps the figures a run summary
reports: ``stops`` (how often it fired) and ``longest_gap_steps`` (the longest wait between two commands
that did not make it fire: the margin of the timeout can be read off a run).
"""


def timeout_steps(timeout_s, step_s):
    """``timeout_s`` as whole steps, at least one when it is > 0; 0 when it is 0 (no watchdog)."""
    if timeout_s <= 0:
        return 0
    return max(1, int(round(timeout_s / step_s)))


class CommandWatchdog(object):
    def __init__(self, timeout_steps):
        if timeout_steps < 0:
            raise ValueError('timeout_steps must be >= 0, got %r' % (timeout_steps,))
        self.timeout_steps = int(timeout_steps)
        self.last_step = None      # step of the latest command, None before the first
        self.stopped = False       # the safe command is in force since the latest command expired
        self.stops = 0
        self.longest_gap_steps = 0

    def commanded(self, step):
        if self.last_step is not None and not self.stopped:
            self.longest_gap_steps = max(self.longest_gap_steps, step - self.last_step)
        self.last_step = step
        self.stopped = False

    def expired(self, step):
        if self.last_step is None or self.stopped:
            return False
        if self.timeout_steps and step - self.last_step > self.timeout_steps:
            self.stopped = True
            self.stops += 1
            return True
        return False

