"""Simulated time for fixed-step simulators: exact time, wall-clock pacing and output schedules. No rospy.

Shared by the servo simulator and the AIR-2 simulator. The API:

``SimClock(step_s, real_time_factor=1.0, start_ns=0, max_lag_s=0.1)``
    ``.step_ns``      the step as exact integer nanoseconds (``step_s`` rounded to 1 ns once; no float drift).
    ``.step_index``   steps taken since the start (0 before the first ``tick``).
    ``.now_ns``       ``start_ns + step_index * step_ns``, an int; ``.now_s`` the same in seconds (float).
    ``.tick()``       advances one step, then sleeps until the wall clock has caught up with
                      ``(now - start) / real_time_factor``; returns the new ``step_index``.
    ``.pacing``       False when ``real_time_factor`` <= 0 or inf: ``tick`` never sleeps (as fast as possible).
    ``.measured_rtf()``  simulated seconds per wall second since the start (or since the last rebase).
    ``.overruns``     how often the simulation fell more than ``max_lag_s`` (wall) behind its pace and
                      dropped the lag instead of racing to make it up (0 while it keeps up).
    ``.reset(start_ns=0)``  back to step 0 at ``start_ns``, pacing from now.

``Schedule(rate_hz, step_s)``
    A periodic output at its own rate on the step grid: every ``.period_steps`` steps
    (``round(1 / (rate_hz * step_s))``, at least 1, so a rate above the step rate means every step).
    ``.due(step_index)`` is True on the steps it is due, starting with step 0. ``.rate_hz`` is the rate
    actually delivered (the asked one when it divides the step rate). ``rate_hz`` <= 0 never fires.

Typical loop::

    clock = SimClock(1e-3, real_time_factor=rtf)
    encoder, clock_out = Schedule(100, 1e-3), Schedule(1000, 1e-3)
    publish_clock(clock.now_ns)                      # before the first step, so waiting nodes start
    while running:
        physics.step()
        k = clock.tick()
        if clock_out.due(k): publish_clock(clock.now_ns)
        if encoder.due(k): publish_encoder(clock.now_ns)

``run_summary(clock, wall_s, cpu_s)``: a simulator's closing figures as a sentence (simulated and wall
seconds, the real-time factor kept, CPU, pacing overruns).

``wall`` and ``sleep`` can be injected (both in seconds, ``wall`` monotonic) to test pacing without waiting.
"""
import math
import time


def to_ns(seconds):
    """Seconds (float) -> integer nanoseconds, rounded to the nearest."""
    return int(round(float(seconds) * 1e9))


class SimClock(object):
    def __init__(self, step_s, real_time_factor=1.0, start_ns=0, max_lag_s=0.1, wall=time.monotonic,
                 sleep=time.sleep):
        step_s = float(step_s)
        if not (math.isfinite(step_s) and step_s > 0):
            raise ValueError('step_s must be finite and > 0, got %r' % (step_s,))
        self.step_ns = to_ns(step_s)
        if self.step_ns < 1:
            raise ValueError('step_s must be at least 1 ns, got %r' % (step_s,))
        rtf = float(real_time_factor)
        if math.isnan(rtf):
            raise ValueError('real_time_factor must not be NaN')
        self.real_time_factor = rtf
        self.pacing = 0 < rtf < math.inf
        self.max_lag_s = float(max_lag_s)
        self._wall, self._sleep = wall, sleep
        self.overruns = 0
        self.reset(start_ns)

    def reset(self, start_ns=0):
        self.start_ns = int(start_ns)
        self.step_index = 0
        self._rebase()

    def _rebase(self):
        """Pace from here: the present step is due now on the wall clock."""
        self._base_wall = self._wall()
        self._base_step = self.step_index

    @property
    def now_ns(self):
        return self.start_ns + self.step_index * self.step_ns

    @property
    def now_s(self):
        return self.now_ns / 1e9          # one correctly rounded division, no accumulated error

    def tick(self):
        self.step_index += 1
        if self.pacing:
            due = self._base_wall + (self.step_index - self._base_step) * self.step_ns * 1e-9 / self.real_time_factor
            ahead = due - self._wall()
            if ahead > 0:
                self._sleep(ahead)
            elif -ahead > self.max_lag_s:
                self.overruns += 1
                self._rebase()
        return self.step_index

    def measured_rtf(self):
        wall = self._wall() - self._base_wall
        sim = (self.step_index - self._base_step) * self.step_ns * 1e-9
        return sim / wall if wall > 0 else math.inf


class Schedule(object):
    def __init__(self, rate_hz, step_s):
        rate_hz, step_s = float(rate_hz), float(step_s)
        if not (math.isfinite(step_s) and step_s > 0):
            raise ValueError('step_s must be finite and > 0, got %r' % (step_s,))
        if math.isnan(rate_hz):
            raise ValueError('rate_hz must not be NaN')
        if rate_hz <= 0:
            self.period_steps, self.rate_hz = 0, 0.0
        else:
            self.period_steps = max(1, int(round(1.0 / (rate_hz * step_s))))
            self.rate_hz = 1.0 / (self.period_steps * step_s)

    def due(self, step_index):
        return self.period_steps > 0 and step_index % self.period_steps == 0


def run_summary(clock, wall_s, cpu_s):
    sim = clock.step_index * clock.step_ns * 1e-9
    return ('ran %.3f s simulated in %.3f s wall (real-time factor %.2f), CPU %.3f s (%.3f s per simulated s), '
            '%d pacing overruns' % (sim, wall_s, sim / wall_s if wall_s > 0 else math.inf, cpu_s,
                                    cpu_s / sim if sim > 0 else 0.0, clock.overruns))
