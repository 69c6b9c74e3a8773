"""The latest reading of each sensor a controller needs, with the time it came in: is it fit to control
with? Pure (times are seconds of ROS time, floats), so the freshness rules are tested without a master.

A reading is unfit when none has come yet, when it came in "after" now because ROS time jumped back
(a simulator restart: it is the old world's), or when it is older than the sensor timeout.

Falling behind the clock is not silence: while a goal runs, the control loop calls ``stepping(now,
max_gap)`` at every step it actually runs, and a sensor's silence grows by at most ``max_gap`` per step.
A controller descheduled for a while (at 10x real time, 50 wall ms are 0.5 s of ROS time) wakes to a
clock that ran ahead of readings still waiting in its sockets: counted that way, the steps it did not run
do not count as silence. ``stop_stepping()`` (no goal) goes back to the plain age ``now - arrival``.
Each reading's arrival on the wall clock is kept too (``arrivals``), for the wall-clock liveness check.

A reading's age in ROS time is also no more than its age on the wall clock times the pace of ROS time
times ``PACE_MARGIN``: a process whose ROS time lagged when the reading came in (its clock thread behind
the reader, then catching up) would otherwise take a reading a few wall ms old for one half a second
old, even at a goal's first step. The pace (ROS s per wall s, or None when unknown) comes from
``pace_from(pace)``: the control server gives its clock's (``control.timing.TimeFactorMeter``), which sees
every /clock batch whether a sensor speaks or not, so the bound holds from a goal's first step.
"""
import threading
import time

PACE_MARGIN = 2.0       # the pace may rise (a catching-up simulator) since it was measured


class Sensor(object):
    """How a sensor is named in an abort reason: ``missing`` as in "no <missing> yet", ``silent`` as in
    "<silent> silent for 0.512 s"."""

    def __init__(self, key, missing, silent):
        self.key, self.missing, self.silent = key, missing, silent


class Readings(object):
    """Thread-safe latest values of ``sensors`` (a list of ``Sensor``): a callback ``put``s, the control
    step asks ``fresh``. The lock is a leaf lock: nothing else is taken while it is held."""

    def __init__(self, sensors, wall=time.monotonic):
        self._sensors = list(sensors)
        self._wall = wall
        self._lock = threading.Lock()
        self._values = {s.key: None for s in self._sensors}
        self._at = {s.key: None for s in self._sensors}
        self._count = {s.key: 0 for s in self._sensors}
        self._wall_at = {s.key: None for s in self._sensors}
        self._silence = None   # while stepping: key -> (count seen, silence s); with self._stepped_at
        self._pace = lambda: None

    def pace_from(self, pace):
        """``pace()``: ROS s per wall s of this process's ROS time lately, or None (unknown). Called
        outside this object's lock."""
        self._pace = pace

    def put(self, key, value, at, arrived_wall=None):
        """``at``: ROS s it came in; ``arrived_wall``: when, on this object's wall clock, if earlier than now
        (a reading taken from its queue some time after it arrived)."""
        wall = self._wall() if arrived_wall is None else min(arrived_wall, self._wall())
        with self._lock:
            self._values[key], self._at[key] = value, at
            self._count[key] += 1
            self._wall_at[key] = wall

    def _age(self, now, at, wall_at, wall_now, pace):
        """``now - at``, but no more than the ROS time the wall time since the arrival can hold."""
        age = now - at
        if pace is not None and age > 0:
            age = min(age, max(0.0, wall_now - wall_at) * pace * PACE_MARGIN)
        return age

    def arrivals(self):
        """(sensor's ``silent`` name, wall time of its last message or None) for each sensor."""
        with self._lock:
            return [(s.silent, self._wall_at[s.key]) for s in self._sensors]

    def stepping(self, now, max_gap):
        """A control step runs at ``now``: a sensor with a new reading since the last step is as old as
        that reading, but no older than one step (``max_gap``); one without grows older by the time since
        the last step, at most ``max_gap``.

        Why a new reading is capped too: a process descheduled as a whole wakes to a clock thread, a
        reader thread and the control thread racing. The reader may hand over a reading that waited
        while ROS time still read the old value, then the clock jumps: ``now - at`` is then the time the
        process did not run, not silence, even for a reading taken that very step."""
        pace = self._pace()
        wall_now = self._wall()
        with self._lock:
            last = self._silence
            silence = {}
            for s in self._sensors:
                key, count, at = s.key, self._count[s.key], self._at[s.key]
                if at is None:
                    continue
                age = max(0.0, self._age(now, at, self._wall_at[key], wall_now, pace))
                if last is None:
                    silence[key] = (count, age)
                elif key not in last[0] or last[0][key][0] != count:
                    silence[key] = (count, min(age, max_gap))
                else:
                    gap = min(max(0.0, now - last[1]), max_gap)
                    silence[key] = (count, last[0][key][1] + gap)
            self._silence = (silence, now)

    def stop_stepping(self):
        with self._lock:
            self._silence = None

    def latest(self, key):
        """The last value of ``key`` (or None), however old."""
        with self._lock:
            return self._values[key]

    def fresh(self, now, timeout, clock=None):
        """(values in sensor order, None), or (None, why they are not fit to control with).

        ``clock``: a function giving ROS time now, called after the readings were taken, so that a
        reading that came in between ``now`` and then is not taken for one from before a jump. (Read
        before them, a reading could come in, stamped later, between the two, and read as "no reading
        since ROS time jumped back" with no jump.)"""
        pace = self._pace()
        wall_now = self._wall()
        with self._lock:
            snapshot = [(s, self._values[s.key], self._at[s.key], self._wall_at[s.key]) for s in self._sensors]
            silence = self._silence[0] if self._silence is not None else {}
        clock_now = clock() if clock is not None else None
        values = []
        for sensor, value, at, wall_at in snapshot:
            if at is None:
                return None, 'no %s yet' % sensor.missing
            age = self._age(now, at, wall_at, wall_now, pace)
            if age < 0 and clock_now is not None and at <= clock_now:
                age = 0.0
            if age < 0:
                return None, 'no %s since ROS time jumped back' % sensor.missing
            if sensor.key in silence:
                age = min(age, silence[sensor.key][1])
            if age > timeout:
                # the wall age too: ROS time runs at the simulator's pace, and the two tell apart a dead
                # sensor from a process that saw ROS time late
                return None, '%s silent for %.3f s (~sensor_timeout %.3f s; its last reading came %.3f wall s ago)' % (
                    sensor.silent, age, timeout, wall_now - wall_at)
            values.append(value)
        return values, None

    def drop_after(self, now):
        """Forgets the readings that came in after ``now`` (before a jump back to ``now``); returns their keys."""
        dropped = []
        with self._lock:
            for key, at in self._at.items():
                if at is not None and at > now:
                    self._values[key] = self._at[key] = None
                    dropped.append(key)
            self._silence = None
        return dropped
