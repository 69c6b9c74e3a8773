"""Step-response figures of a recorded servo response (pure, no rospy): rise time, overshoot, settling
time and steady-state error, as the demo's table and the convergence test report them.

Definitions (``step = setpoint - start``, times from the step's start):

- rise time: from 10 % to 90 % of the step (None if the response never gets to 90 %);
- overshoot: the largest excursion past the setpoint, % of the step (0 if none);
- settling time: when the response enters, for good, the band ``max(band * |step|, min_band)`` around
  the setpoint (None if the last sample is still outside);
- steady-state error: setpoint minus the mean position over the last ``ss_window`` s.
"""


def step_metrics(times, positions, start, setpoint, band=0.02, min_band=0.01, ss_window=0.5):
    """Figures of one step; ``times`` (s, ascending, the first is the step's start) and ``positions``."""
    if len(times) != len(positions) or not times:
        raise ValueError('need as many times as positions, at least one')
    t0 = times[0]
    step = setpoint - start
    tolerance = max(band * abs(step), min_band)
    figures = {'start': start, 'setpoint': setpoint, 'step': step, 'band': tolerance,
               'rise_time': None, 'overshoot_pct': 0.0, 'settling_time': None}

    if abs(step) > min_band:
        progress = [(y - start) / step for y in positions]
        t10 = next((t for t, p in zip(times, progress) if p >= 0.1), None)
        t90 = next((t for t, p in zip(times, progress) if p >= 0.9), None)
        if t10 is not None and t90 is not None:
            figures['rise_time'] = t90 - t10
        figures['overshoot_pct'] = max(0.0, max(progress) - 1.0) * 100.0

    outside = [i for i, y in enumerate(positions) if abs(setpoint - y) > tolerance]
    if not outside:
        figures['settling_time'] = 0.0
    elif outside[-1] + 1 < len(times):
        figures['settling_time'] = times[outside[-1] + 1] - t0

    tail = [y for t, y in zip(times, positions) if t >= times[-1] - ss_window]
    figures['steady_state_error'] = setpoint - sum(tail) / len(tail)
    return figures


def split_steps(samples):
    """Splits (t, setpoint, position) samples into steps at each change of setpoint.

    Returns a list of (setpoint, times, positions, start) where ``start`` is the position when the
    setpoint changed.
    """
    steps = []
    for t, setpoint, position in samples:
        if not steps or setpoint != steps[-1][0]:
            steps.append((setpoint, [], [], position))
        steps[-1][1].append(t)
        steps[-1][2].append(position)
    return steps


def format_table(rows):
    """A plain-text table of step_metrics dicts (one per step)."""
    def cell(value, fmt):
        return '-' if value is None else fmt % value
    lines = ['%-6s %9s %9s %10s %11s %12s %12s' % (
        'step', 'from', 'to', 'rise (s)', 'overshoot', 'settle (s)', 'ss error')]
    for n, row in enumerate(rows, 1):
        lines.append('%-6d %9.3f %9.3f %10s %10s%% %12s %12s' % (
            n, row['start'], row['setpoint'], cell(row['rise_time'], '%.3f'),
            cell(row['overshoot_pct'], '%.2f'), cell(row['settling_time'], '%.3f'),
            cell(row['steady_state_error'], '%+.4f')))
    return '\n'.join(lines)
