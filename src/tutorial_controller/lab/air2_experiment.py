"""The chapter's AIR-2 experiment (its Figs. 22-25): five set-points in sequence on the tank, node
``air2_experiment``.

1. x_dot (linear motion), 2. y_dot (linear), 3. x_dot + y_dot (linear), 4. x_dot with theta_dot (free),
5. theta_dot alone (orientation), each held ``~hold`` seconds of ROS time through the ``air2_control``
action, at an inspection robot's low speeds. Records the ground truth (``ground_truth/odom``: evaluation
only, the controllers never see it) and the server's feedback, then writes to ``~output_dir``:

* ``air2_path.png``: the path on the sphere (3D, and unrolled as longitude/latitude);
* ``air2_velocities.png``: desired against obtained x_dot, y_dot and theta_dot against time;
* ``air2_table.txt`` and ``air2_results.json``: per set-point and commanded component, rise time
  (10-90 %), overshoot, settling time (into 5 % of the set-point for good, from the set-point's start,
  re-orientation included), steady-state error (mean of the last ``~ss_window`` s; ``step_metrics``), the
  time spent re-orienting the wheels (phases stopping + steering), the modes the switcher chose, and the
  largest air gap to the tank. Ground truth comes at 50 Hz: a rise time of 0.00 means within one sample.

The experiment's targets are checked and printed: steady-state error <= 5 % of each commanded component,
the expected mode throughout every set-point, the robot attached (gap below ``~detach_gap``) all along.
The components a set-point leaves at 0 are bounded too: their mean over the last ``~ss_window``
s within ``DRIFT_LIMIT`` (sideways or forward drift, m/s) or ``SPIN_LIMIT`` (rad/s), so that a robot that
drifts or spins while it holds another component does not pass.
Exits 0 when every target is met, 1 otherwise.

:ROS Parameters:
    ``~hold`` (float, 20.0): s each set-point is held.
    ``~ss_window`` (float, 5.0): s at the end of a set-point averaged for the steady-state error.
    ``~speed`` (float, 0.05): m/s of the linear set-points; ``~turn_rate`` (float, 0.1): rad/s.
    ``~output_dir`` (str, <package>/output/air2).
    ``~tank_radius`` (float, 7.5), ``~wheel_radius`` (float, 0.05): m, to measure the air gap.
    ``~detach_gap`` (float, 0.01): m of air gap under the wheels that counts as detached.
    ``~server_timeout`` (float, 30.0): wall s to wait for the action server.
    ``~stall_timeout`` (float, 20.0): wall s without a ground-truth message that ends the run with an
    error (the simulator died: sim time stopped, and a sim-time sleep would wait for ever).
:Subscribed topics:
    ``ground_truth/odom`` (nav_msgs/Odometry), ``air2_control/feedback``.
"""
import json
import math
import os
import threading

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from nav_msgs.msg import Odometry

from tutorial_controller import params as P
from tutorial_controller.air2.server import ACTION_NAME
from tutorial_controller.air2.switcher import FREE, LINEAR, ORIENTATION
from tutorial_controller.air2.unrolled import unroll
from tutorial_controller.ros.goal_client import STATE_NAMES
from tutorial_controller.ros.node import init_node, read_private
from tutorial_controller.resources import output_dir, package_file
from tutorial_controller.dashboard.step_metrics import step_metrics

AXES = ('x_dot', 'y_dot', 'theta_dot')
TARGET_SS_ERROR = 0.05
# Uncommanded components: 5 % of the experiment's speeds (0.05 m/s, 0.1 rad/s), the commanded ones' band.
DRIFT_LIMIT = 0.0025   # m/s, x_dot or y_dot
SPIN_LIMIT = 0.005     # rad/s, theta_dot
UNCOMMANDED_LIMITS = (DRIFT_LIMIT, DRIFT_LIMIT, SPIN_LIMIT)

PARAMS = [
    P.Param('hold', 20.0, float, P.positive, 's per set-point'),
    P.Param('ss_window', 5.0, float, P.positive, 's averaged for the steady-state error'),
    P.Param('speed', 0.05, float, P.positive, 'm/s'),
    P.Param('turn_rate', 0.1, float, P.positive, 'rad/s'),
    P.Param('output_dir', output_dir('air2'), str, None),
    P.Param('tank_radius', 7.5, float, P.positive, 'm'),
    P.Param('wheel_radius', 0.05, float, P.positive, 'm'),
    P.Param('detach_gap', 0.01, float, P.positive, 'm'),
    P.Param('server_timeout', 30.0, float, P.positive, 'wall s'),
    P.Param('stall_timeout', 20.0, float, P.positive, 'wall s without ground truth that ends the run'),
]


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


class Experiment(object):
    """Runs the set-points; ``namespace`` is the robot's ('' = this node's own, as in the launch file)."""

    def __init__(self, settings, namespace=''):
        from tutorial_controller.msg import MotionControlAction
        self.settings = settings
        self._lock = threading.Lock()
        self.truth, self.feedback, self.odometry = [], [], []
        self.imu_heard = threading.Event()

        def name(relative):
            return rospy.names.ns_join(namespace, relative) if namespace else relative
        self.client = actionlib.SimpleActionClient(name(ACTION_NAME), MotionControlAction)
        rospy.Subscriber(name('ground_truth/odom'), Odometry, self._on_truth, queue_size=50)
        rospy.Subscriber(name('odom'), Odometry, self._on_odometry, queue_size=50)
        rospy.Subscriber(name('imu'), rospy.AnyMsg, lambda _: self.imu_heard.set(), queue_size=1)

    def _on_truth(self, msg):
        t = msg.header.stamp.to_sec()
        tw, p = msg.twist.twist, msg.pose.pose.position
        with self._lock:
            self.truth.append((t, (tw.linear.x, tw.linear.y, tw.angular.z), (p.x, p.y, p.z)))

    def _on_odometry(self, msg):
        tw = msg.twist.twist
        with self._lock:
            self.odometry.append((msg.header.stamp.to_sec(), (tw.linear.x, tw.linear.y, tw.angular.z)))

    def _on_feedback(self, index, fb):
        with self._lock:
            self.feedback.append((rospy.get_rostime().to_sec(), index, fb.mode, fb.phase))

    def _hold(self, until):
        """Waits until ROS time ``until``. The experiment is a driver: its patience with a simulator that
        stopped publishing is wall-clock (``~stall_timeout``); what it records is all ROS time."""
        import time
        heard, heard_at = len(self.truth), time.monotonic()
        while rospy.get_rostime().to_sec() < until and not rospy.is_shutdown():
            time.sleep(0.01)
            if len(self.truth) != heard:
                heard, heard_at = len(self.truth), time.monotonic()
            elif time.monotonic() - heard_at > self.settings['stall_timeout']:
                raise RuntimeError('no ground truth for %.0f wall s: the simulator stopped'
                                   % self.settings['stall_timeout'])

    def run(self):
        from tutorial_controller.msg import MotionControlGoal
        s = self.settings
        if not self.client.wait_for_server(rospy.Duration(s['server_timeout'])):
            raise RuntimeError('no action server %s' % rospy.resolve_name(ACTION_NAME))
        # the server aborts a goal before it has heard the odometry and the IMU
        import time
        deadline = time.monotonic() + s['server_timeout']
        while not (self.odometry and self.truth and self.imu_heard.is_set()):
            if time.monotonic() > deadline or rospy.is_shutdown():
                raise RuntimeError('no odom, imu or ground_truth/odom within %.0f s' % s['server_timeout'])
            time.sleep(0.01)
        rospy.sleep(0.5)
        done = []
        for index, (label, goal, mode) in enumerate(chapter_setpoints(s['speed'], s['turn_rate'])):
            start = rospy.get_rostime().to_sec()
            rospy.loginfo('%s: set-point %s = %r (%s motion expected) for %.0f s', rospy.get_name(), label,
                          goal, mode, s['hold'])
            # the feedback is filed under its goal: the previous goal's may still arrive after ``start``
            self.client.send_goal(MotionControlGoal(*goal),
                                  feedback_cb=lambda fb, index=index: self._on_feedback(index, fb))
            self._hold(start + s['hold'])
            state = self.client.get_state()
            ended_early = None if state == GoalStatus.ACTIVE else '%s: %s' % (
                STATE_NAMES.get(state, state), self.client.get_goal_status_text())
            if ended_early:
                rospy.logerr('%s: set-point %s ended early: %s', rospy.get_name(), label, ended_early)
            done.append((label, goal, mode, start, rospy.get_rostime().to_sec(), ended_early))
        self.client.cancel_all_goals()
        with self._lock:
            truth, feedback, self.recorded_odometry = list(self.truth), list(self.feedback), list(self.odometry)
        return evaluate(done, truth, feedback, s['ss_window'], s['wheel_radius'], s['tank_radius'],
                        s['detach_gap']), truth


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
    plot(rows, truth, output_dir, tank_radius, odometry)
    print(table)
    print(verdict)
    print('written: %s/{air2_path.png, air2_velocities.png, air2_table.txt, air2_results.json}' % output_dir)
    return met


def standalone(real_time_factor=4.0, hold=None):
    """The whole experiment from a shell, as the demo runs its servo experiments: a private master on a
    free port (``processes.RosSession``), air2.launch headless on sim time, the set-points, the outputs, then
    everything shut down. Returns True when every target is met."""
    import yaml
    from tutorial_controller.lab import processes
    master = processes.RosSession('air2_experiment')
    # the 2 s sensor timeout: see launch/air2_experiment.launch
    launch = processes.start_launch('air2.launch', real_time_factor='%g' % real_time_factor, client='false',
                               sensor_timeout='2.0')
    try:
        with open(package_file('config', 'air2.yaml')) as stream:
            raw = {k: v for k, v in yaml.safe_load(stream).items() if k in ('tank_radius', 'wheel_radius')}
        if hold is not None:
            raw['hold'] = hold
        settings = P.validate(PARAMS, raw)
        experiment = Experiment(settings, namespace='/air2')
        rows, truth = experiment.run()
    finally:
        processes.stop_process(launch)
        master.stop()
    return write_outputs(rows, truth, experiment.recorded_odometry, settings['output_dir'], settings['tank_radius'])


def main():
    """``air2_experiment``: a node in the robot's namespace (launch/air2_experiment.launch, or
    ``rosrun tutorial_controller air2_experiment __ns:=air2`` next to a running air2.launch); with
    ``--standalone [--rtf X] [--hold S]`` it starts its own master and air2.launch (for ``make demo``).
    Exits 0 only when every target is met."""
    import argparse
    parser = argparse.ArgumentParser(description='AIR-2 five-set-point experiment (the chapter\'s Figs. 22-25)')
    parser.add_argument('--standalone', action='store_true', help='start a master and air2.launch first')
    parser.add_argument('--rtf', type=float, default=4.0, help='real-time factor with --standalone')
    parser.add_argument('--hold', type=float, default=None, help='s per set-point with --standalone')
    args = parser.parse_args(rospy.myargv()[1:])
    if args.standalone:
        raise SystemExit(0 if standalone(args.rtf, args.hold) else 1)
    init_node('air2_experiment')
    settings = read_private(PARAMS)
    experiment = Experiment(settings)
    rows, truth = experiment.run()
    met = write_outputs(rows, truth, experiment.recorded_odometry, settings['output_dir'], settings['tank_radius'])
    raise SystemExit(0 if met else 1)
