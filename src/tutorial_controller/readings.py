"""The latest reading of each sensor a controller needs, with the time it came in: is it fit to control
with? Pure (times are seconds of ROS time, floats), so the freshness rules are tested without a master.

A reading is unfit when none has come yet, when it came in "after" now because ROS time jumped back
(a simulator restart: it is the old world's), or when it is older than the sensor timeout.
"""
import threading


class Sensor(object):
    """How a sensor is named in an abort reason: ``missing`` as in "no <missing> yet", ``silent`` as in
    "<silent> silent for 0.512 s"."""

    def __init__(self, key, missing, silent):
        self.key, self.missing, self.silent = key, missing, silent


class Readings(object):
    """Thread-safe latest values of ``sensors`` (a list of ``Sensor``): a callback ``put``s, the control
    step asks ``fresh``. The lock is a leaf lock: nothing else is taken while it is held."""

    def __init__(self, sensors):
        self._sensors = list(sensors)
        self._lock = threading.Lock()
        self._values = {s.key: None for s in self._sensors}
        self._at = {s.key: None for s in self._sensors}

    def put(self, key, value, at):
        with self._lock:
            self._values[key], self._at[key] = value, at

    def latest(self, key):
        """The last value of ``key`` (or None), however old."""
        with self._lock:
            return self._values[key]

    def fresh(self, now, timeout, clock_now=None):
        """(values in sensor order, None), or (None, why they are not fit to control with).

        ``clock_now``: the clock read again after the readings were taken, so that a reading that came in
        between ``now`` and then is not taken for one from before a jump."""
        with self._lock:
            snapshot = [(s, self._values[s.key], self._at[s.key]) for s in self._sensors]
        values = []
        for sensor, value, at in snapshot:
            if at is None:
                return None, 'no %s yet' % sensor.missing
            age = now - at
            if age < 0 and clock_now is not None and at <= clock_now:
                age = 0.0
            if age < 0:
                return None, 'no %s since ROS time jumped back' % sensor.missing
            if age > timeout:
                return None, '%s silent for %.3f s (~sensor_timeout %.3f s)' % (sensor.silent, age, timeout)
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
        return dropped
