"""The chapter's servo steps on two middlewares, side by side, pure: the set-point schedule both runs follow,
and their step responses compared and drawn on one figure.

A trace (what ``lab.step_trace`` records on ROS 1 and ``lab.ros2_step_trace`` on ROS 2, as JSON) is a dict:
``middleware``, ``setpoints``, ``hold_s``, ``encoder`` ([sim s, position] of every reading: the simulator's
stamps), ``starts`` (sim s of the server's first control step of each goal: its own stamp) and ``errors``
([sim s, setpoint, position, error] of /control/error). Each step is compared from its own start: the
positions of both runs at ``start + k * COMPARE_DT_S``, interpolated between readings, over the shorter of
the two steps less ``COMPARE_MARGIN_S``, the second run's start moved within ``ALIGN_S`` to match best.
"""
import json
import math

PID_SETPOINTS = (1.0, -1.0, 2.0, 0.5)   # rad: four steps, as in the chapter's Fig. 11
PID_HOLD_S = 10.0                         # simulated s per setpoint
READY_S = 1.0           # sim s both runs wait, once everyone is connected, before the first set-point
COMPARE_DT_S = 0.01     # s between compared samples (the encoder's 100 Hz)
COMPARE_MARGIN_S = 0.1  # s left out at the end of each hold
# s: each step's start is the server's first step as each run could date it, to within an encoder period or
# two (ROS 2's from DDS send times and the simulator's paced, bursty sends); the comparison takes the
# alignment of the two within this that matches best, and reports it
ALIGN_S = 0.03
MATCH_RMS = 0.02        # rad: two ports of one controller on one simulation match within this per step


def setpoint_times(setpoints, hold_s, first_s):
    """Sim s at which each set-point is sent: every ``hold_s`` from ``first_s``, ``READY_S`` after everyone
    is connected (the servo rests at its start until then, so both runs start from the same state). A step
    then lasts ``hold_s`` plus the difference of two goals' latencies, whatever each middleware's latency."""
    return [first_s + k * hold_s for k in range(len(setpoints))]


def wait_until(predicate, timeout, poll=0.01):
    """A driver's own patience, on the wall clock (what it records is sim time)."""
    import time
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            return False
        time.sleep(poll)
    return True


WARM_UP = 0.0   # rad: the set-point sent until it runs, before the steps: the servo rests at 0 under it


def drive(setpoints, hold_s, sim_now, publish, running, patience, what):
    """Sends the set-points (``publish(value)``) on the schedule, ``sim_now()`` being the simulator's time
    as the driver hears it (the latest encoder stamp; <= 0 before the first), then waits out the last hold; RuntimeError when sim time stalls. First
    ``WARM_UP``, again every half wall second until ``running(WARM_UP)`` says its goal stepped: a message
    sent as the client's subscription is being matched can be lost, and the first goal of a fresh client
    and server may take a while; the servo at rest at 0 stays there under it, so both runs start their
    steps from the same state."""
    if not wait_until(lambda: sim_now() > 0, patience):
        raise RuntimeError('%s: no encoder reading heard' % what)
    deadline = patience
    while not running(WARM_UP):
        publish(WARM_UP)
        wait_until(lambda: running(WARM_UP), 0.5)
        deadline -= 0.5
        if deadline < 0:
            raise RuntimeError('%s: the warm-up goal never ran' % what)
    times = setpoint_times(setpoints, hold_s, sim_now() + READY_S)
    for setpoint, at in zip(list(setpoints) + [None], times + [times[-1] + hold_s + 0.2]):
        if not wait_until(lambda: sim_now() >= at, patience):
            raise RuntimeError('%s: sim time stalled at %.2f s' % (what, sim_now()))
        if setpoint is not None:
            publish(setpoint)


def _interp(times, values, t):
    """Linear interpolation in sorted ``times`` (no extrapolation: None outside)."""
    import bisect
    i = bisect.bisect_left(times, t)
    if i == 0 and times and times[0] == t:
        return values[0]
    if i == 0 or i >= len(times):
        return None
    t0, t1 = times[i - 1], times[i]
    return values[i - 1] + (values[i] - values[i - 1]) * (t - t0) / (t1 - t0)


def step_length(trace, index):
    """Sim s from the step's start to the next one's (the hold for the last)."""
    starts = trace['starts']
    return starts[index + 1] - starts[index] if index + 1 < len(starts) else trace['hold_s']


def step_response(trace, index, length, shift=0.0):
    """(s since the step's start, position) of step ``index`` of ``trace`` over ``length`` s, the start
    moved by ``shift`` s."""
    start = trace['starts'][index] + shift
    times = [t for t, _ in trace['encoder']]
    positions = [p for _, p in trace['encoder']]
    samples, k = [], 0
    while k * COMPARE_DT_S <= length - COMPARE_MARGIN_S:
        value = _interp(times, positions, start + k * COMPARE_DT_S)
        if value is not None:
            samples.append((k * COMPARE_DT_S, value))
        k += 1
    return samples


def compare(a, b):
    """Per step: the RMS difference (rad) of the two runs' responses and the samples compared."""
    rows = []
    for index, setpoint in enumerate(a['setpoints']):
        length = min(step_length(a, index), step_length(b, index)) - ALIGN_S
        ra = dict(step_response(a, index, length))
        best = None
        for k in range(-int(round(ALIGN_S * 1000)), int(round(ALIGN_S * 1000)) + 1):
            rb = dict(step_response(b, index, length, k / 1000.0))
            common = [t for t in ra if t in rb]
            if not common:
                continue
            rms = math.sqrt(sum((ra[t] - rb[t]) ** 2 for t in common) / len(common))
            if best is None or rms < best[0]:
                best = (rms, k / 1000.0, common, rb)
        rms, shift, common, rb = best if best else (float('nan'), 0.0, [], {})
        rows.append({'setpoint': setpoint, 'samples': len(common), 'rms_rad': rms, 'seconds': length,
                     'shift_s': shift, 'max_rad': max((abs(ra[t] - rb[t]) for t in common), default=float('nan'))})
    return rows


def load(path):
    with open(path) as stream:
        return json.load(stream)


def plot_overlay(traces, title, path):
    """One figure: each trace's position against time since its first step, and the set-points."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(9, 6))
    styles = ['-', '--']
    for n, trace in enumerate(traces):
        t0 = trace['starts'][0]
        times = [t - t0 for t, _ in trace['encoder'] if t >= t0]
        positions = [p for t, p in trace['encoder'] if t >= t0]
        top.plot(times, positions, styles[n % 2], label='position, %s' % trace['middleware'])
        errors = [(t - t0, e) for t, _, _, e in trace['errors'] if t >= t0]
        bottom.plot([t for t, _ in errors], [e for _, e in errors], styles[n % 2], label='error, %s' % trace['middleware'])
    first = traces[0]
    steps_t, steps_v = [], []
    for k, setpoint in enumerate(first['setpoints']):
        steps_t += [k * first['hold_s'], (k + 1) * first['hold_s']]
        steps_v += [setpoint, setpoint]
    top.plot(steps_t, steps_v, ':', color='0.3', label='setpoint')
    top.set_ylabel('angle (rad)')
    top.set_title(title)
    top.legend(loc='best', fontsize=8)
    bottom.set_xlabel('simulated time since the first step (s)')
    bottom.set_ylabel('error (rad)')
    bottom.legend(loc='best', fontsize=8)
    for axis in (top, bottom):
        axis.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
