"""The chapter's AIR-2 experiment without its middleware: the five set-points, their evaluation against the
targets, the table and the plots. ``lab.air2_experiment`` runs it on ROS 1, ``lab.ros2_air2_experiment``
on ROS 2.
"""
import json
import math
import os

from tutorial_controller.air2.switcher import FREE, LINEAR, ORIENTATION
from tutorial_controller.air2.unrolled import unroll
from tutorial_controller.dashboard.step_metrics import step_metrics

AXES = ('x_dot', 'y_dot', 'theta_dot')
TARGET_SS_ERROR = 0.05
# Uncommanded components: 5 % of the experiment's speeds (0.05 m/s, 0.1 rad/s), the commanded ones' band.
DRIFT_LIMIT = 0.0025   # m/s, x_dot or y_dot
SPIN_LIMIT = 0.005     # rad/s, theta_dot
UNCOMMANDED_LIMITS = (DRIFT_LIMIT, DRIFT_LIMIT, SPIN_LIMIT)

def chapter_setpoints(speed, turn_rate):
    """The five set-points: (label, (x_dot, y_dot, theta_dot), the mode the switcher must pick)."""
    diagonal = speed / math.sqrt(2.0)
    return [
        ('x_dot', (speed, 0.0, 0.0), LINEAR),
        ('y_dot', (0.0, speed, 0.0), LINEAR),
        ('x_dot + y_dot', (diagonal, diagonal, 0.0), LINEAR),
        ('x_dot + theta_dot', (speed, 0.0, turn_rate), FREE),
        ('theta_dot', (0.0, 0.0, turn_rate), ORIENTATION),
    ]


def evaluate(setpoints, truth, feedback, ss_window, wheel_radius, tank_radius, detach_gap):
    """Figures per set-point from the recordings (pure).

    ``setpoints``: (label, goal, mode, t_start, t_end, how the goal ended early or None); ``truth``: (t, xi, position) samples;
    ``feedback``: (t, set-point index, mode, phase) samples. Returns a list of dicts.
    """
    rows = []
    previous_goal = (0.0, 0.0, 0.0)
    for index, (label, goal, mode, start, end, ended_early) in enumerate(setpoints):
        samples = [(t, xi, pos) for t, xi, pos in truth if start <= t < end]
        fb = [(t, m, ph) for t, i, m, ph in feedback if i == index]
        row = {'label': label, 'goal': list(goal), 'expected_mode': mode, 'start': start, 'end': end,
               'modes': sorted({m for _, m, _ in fb}), 'axes': {}, 'uncommanded': {}, 'ended_early': ended_early}
        # Re-orienting: feedback samples outside the driving phase, each worth its interval.
        reorienting = 0.0
        for (t0, _, phase), (t1, _, _) in zip(fb, fb[1:]):
            if phase != 'driving':
                reorienting += t1 - t0
        row['reorienting_time'] = reorienting
        drive_start = next((t for t, _, phase in fb if phase == 'driving'), end)
        gaps = [math.sqrt(sum(c * c for c in pos)) - tank_radius - wheel_radius for _, _, pos in samples]
        row['max_gap'] = max(gaps) if gaps else None
        row['attached'] = bool(gaps) and max(gaps) < detach_gap
        row['mode_ok'] = bool(fb) and row['modes'] == [mode]
        ok = row['mode_ok'] and row['attached'] and ended_early is None
        tail = [xi for t, xi, _ in samples if t >= end - ss_window]
        for k, axis in enumerate(AXES):
            if goal[k] == 0.0 and tail:
                # held at 0: the mean over the steady-state window, against its stated limit
                mean = sum(xi[k] for xi in tail) / len(tail)
                row['uncommanded'][axis] = {'mean': mean, 'limit': UNCOMMANDED_LIMITS[k],
                                            'ok': abs(mean) <= UNCOMMANDED_LIMITS[k]}
                ok = ok and row['uncommanded'][axis]['ok']
            if goal[k] == 0.0 or not samples:
                continue
            times = [t for t, _, _ in samples]
            values = [xi[k] for _, xi, _ in samples]
            # A set-point that re-oriented the wheels starts from standstill (the sequencer stopped them);
            # one that did not, from the previous set-point.
            origin = 0.0 if reorienting > 0 else previous_goal[k]
            # settling: into the target's band, 5 % of the set-point, for good, from the set-point's start
            figures = step_metrics(times, values, start=origin, setpoint=goal[k], band=TARGET_SS_ERROR,
                                   min_band=1e-9, ss_window=ss_window)
            if reorienting > 0:
                # rise and overshoot of the drive from standstill, not of the previous set-point's speed
                # still there while the wheels stop
                drive = [(t, v) for t, v in zip(times, values) if t >= drive_start]
                if drive:
                    step = step_metrics([t for t, _ in drive], [v for _, v in drive], start=0.0,
                                        setpoint=goal[k], band=TARGET_SS_ERROR, min_band=1e-9,
                                        ss_window=ss_window)
                    figures['rise_time'], figures['overshoot_pct'] = step['rise_time'], step['overshoot_pct']
            figures['ss_error_pct'] = 100.0 * abs(figures['steady_state_error']) / abs(goal[k])
            figures['ss_ok'] = figures['ss_error_pct'] <= 100.0 * TARGET_SS_ERROR
            ok = ok and figures['ss_ok']
            row['axes'][axis] = figures
        row['ok'] = ok and bool(row['axes'])
        rows.append(row)
        previous_goal = goal
    return rows


def format_rows(rows):
    def cell(value, fmt):
        return '-' if value is None else fmt % value
    lines = ['%-18s %-11s %-9s %8s %9s %10s %10s %10s %12s %9s %4s' % (
        'set-point', 'mode', 'axis', 'goal', 'rise (s)', 'overshoot', 'settle (s)', 'ss error', 'reorient (s)',
        'gap (mm)', 'ok')]
    for row in rows:
        for axis, f in row['axes'].items():
            lines.append('%-18s %-11s %-9s %8.4f %9s %9s%% %10s %9s%% %12.2f %9s %4s' % (
                row['label'], '/'.join(row['modes']) or '-', axis, f['setpoint'], cell(f['rise_time'], '%.2f'),
                cell(f['overshoot_pct'], '%.1f'), cell(f['settling_time'], '%.2f'), cell(f['ss_error_pct'], '%.2f'),
                row['reorienting_time'],
                cell(None if row['max_gap'] is None else 1000 * row['max_gap'], '%.2f'),
                'yes' if (f['ss_ok'] and row['mode_ok'] and row['attached']) else 'NO'))
    for row in rows:
        for axis, u in row.get('uncommanded', {}).items():
            lines.append('%-18s %-11s %-9s %8s   held at 0: mean %+.4f (limit %.4f) %s' % (
                row['label'], '/'.join(row['modes']) or '-', axis, '0', u['mean'], u['limit'],
                'yes' if u['ok'] else 'NO'))
    for row in rows:
        if row['ended_early']:
            lines.append('%s: the goal ended early: %s' % (row['label'], row['ended_early']))
    return '\n'.join(lines)


def plot(rows, truth, output_dir, tank_radius, odometry=()):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    import numpy as np

    times = np.array([t for t, _, _ in truth])
    xi = np.array([x for _, x, _ in truth])
    pos = np.array([p for _, _, p in truth])
    colours = plt.rcParams['axes.prop_cycle'].by_key()['color']

    def span(row):
        return (times >= row['start']) & (times < row['end'])

    # Path on the sphere
    fig = plt.figure(figsize=(12, 5.5))
    ax = fig.add_subplot(1, 2, 1, projection='3d')
    along, up = unroll(pos[:, 0], pos[:, 1], pos[:, 2], tank_radius)
    lon, lat = along / tank_radius, up / tank_radius
    pad = max(0.05, 0.6 * max(np.ptp(lon), np.ptp(lat)))
    u = np.linspace(lon.mean() - pad, lon.mean() + pad, 20)
    v = np.linspace(lat.mean() - pad, lat.mean() + pad, 20)
    uu, vv = np.meshgrid(u, v)
    ax.plot_wireframe(tank_radius * np.cos(vv) * np.cos(uu), tank_radius * np.cos(vv) * np.sin(uu),
                      tank_radius * np.sin(vv), color='0.8', linewidth=0.5)
    for n, row in enumerate(rows):
        sel = span(row)
        ax.plot(pos[sel, 0], pos[sel, 1], pos[sel, 2], color=colours[n % len(colours)], label=row['label'])
    ax.set_xlabel('x (m)'), ax.set_ylabel('y (m)'), ax.set_zlabel('z (m)')
    ax.set_title('AIR-2 path on the %.0f m sphere' % (2 * tank_radius))
    ax.legend(fontsize=8)
    ax2 = fig.add_subplot(1, 2, 2)
    for n, row in enumerate(rows):
        sel = span(row)
        ax2.plot(along[sel], up[sel], color=colours[n % len(colours)], label=row['label'])
    ax2.plot(along[:1], up[:1], 'ko', label='start')
    ax2.set_xlabel('along the equator, R * longitude (m)'), ax2.set_ylabel('up the tank, R * latitude (m)')
    ax2.set_aspect('equal', adjustable='datalim'), ax2.grid(True), ax2.legend(fontsize=8)
    ax2.set_title('unrolled')
    fig.tight_layout()
    fig.savefig(os.path.join(output_dir, 'air2_path.png'), dpi=110)
    plt.close(fig)

    # Desired against obtained velocities
    fig, axes = plt.subplots(3, 1, figsize=(11, 8.5), sharex=True)
    units = ('m/s', 'm/s', 'rad/s')
    for k, (axis, ax) in enumerate(zip(AXES, axes)):
        ax.plot(times, xi[:, k], color='tab:blue', linewidth=0.8, label='obtained (ground truth)')
        if len(odometry):
            ax.plot([t for t, _ in odometry], [v[k] for _, v in odometry], color='tab:green', linewidth=0.6,
                    alpha=0.7, label='odometry (encoders)')
        desired_t, desired_v = [], []
        for row in rows:
            desired_t += [row['start'], row['end']]
            desired_v += [row['goal'][k]] * 2
        ax.plot(desired_t, desired_v, color='tab:red', linewidth=1.5, label='desired')
        for row in rows:
            ax.axvline(row['start'], color='0.7', linewidth=0.5)
        ax.set_ylabel('%s (%s)' % (axis, units[k])), ax.grid(True)
        ax.legend(loc='upper right', fontsize=8)
    axes[0].set_title('AIR-2: desired and obtained x_dot, y_dot, theta_dot (set-points: %s)'
                      % ', '.join(r['label'] for r in rows), fontsize=9)
    axes[-1].set_xlabel('time (s, simulated)')
    fig.tight_layout()
    fig.savefig(os.path.join(output_dir, 'air2_velocities.png'), dpi=110)
    plt.close(fig)


def write_outputs(rows, truth, odometry, output_dir, tank_radius):
    """Writes the table, the JSON and the PNGs; prints the table; returns True when every target is met."""
    output_dir = os.path.normpath(output_dir)
    os.makedirs(output_dir, exist_ok=True)
    table = format_rows(rows)
    met = all(row['ok'] for row in rows)
    verdict = 'targets %s: steady-state error <= %.0f %% in every mode, the right mode every time, attached' % (
        'MET' if met else 'NOT MET', 100 * TARGET_SS_ERROR)
    with open(os.path.join(output_dir, 'air2_table.txt'), 'w') as stream:
        stream.write(table + '\n' + verdict + '\n')
    with open(os.path.join(output_dir, 'air2_results.json'), 'w') as stream:
        json.dump(rows, stream, indent=1)
    try:
        import matplotlib  # noqa: F401 (the ROS 2 venv has none: the table and the JSON only)
        plots = True
    except ImportError:
        plots = False
    if plots:
        plot(rows, truth, output_dir, tank_radius, odometry)
    print(table)
    print(verdict)
    print('written: %s/{%sair2_table.txt, air2_results.json}' % (
        output_dir, 'air2_path.png, air2_velocities.png, ' if plots else ''))
    return met
