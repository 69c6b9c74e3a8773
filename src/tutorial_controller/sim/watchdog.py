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


def stop_after_last_command(readings, same=1e-4, at_rest=1e-3):
    """How a velocity-mode servo stopped, read off its encoder: ``readings`` are (stamp, position, velocity),
    ending at rest. While a controller commands, the speed changes from one reading to the next; once the
    commands stop, the last one holds the speed exactly (a plateau, within ``same``) until the watchdog
    stops the servo. Returns (stamp of the plateau's first reading, its speed, stamp of the first reading
    of the final rest, the position there), or None when the readings do not end at rest after moving.
    The last command reached the servo within one reading period before the plateau's first reading."""
    rest = len(readings)
    while rest > 0 and abs(readings[rest - 1][2]) < at_rest:
        rest -= 1
    if rest == len(readings) or rest < 2:
        return None
    end = rest - 1
    if abs(readings[end][2] - readings[end - 1][2]) > same:     # one reading caught mid-deceleration
        end -= 1
    start = end
    while start > 0 and abs(readings[start - 1][2] - readings[end][2]) <= same:
        start -= 1
    return readings[start][0], readings[end][2], readings[rest][0], readings[rest][1]
