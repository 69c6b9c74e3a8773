"""The README demo: the chapter's Fig. 11 experiment, headless, on simulated time.

``rosrun tutorial_controller demo [--rtf X] [--out DIR] [label ...]`` starts its own ROS master on a free
port, then runs each experiment of ``EXPERIMENTS`` (all, or those named) in turn: launches its launch
file headless on sim time, sends its setpoints on ``/cmd_pos``, records ``/control/error``, and writes
``<label>.png`` (setpoint, position and error against time) and ``<label>_metrics.json`` under
``output/demo/`` of the checkout, printing a table of rise time, overshoot, settling time and
steady-state error per step. Exit status 0 only when every step converged (``converged``).

``--record DIR`` records each live run into ``DIR/<label>.bag`` as well (the launch file's ``record:=true``);
``--bag BAG label`` makes the same figures from a recorded run instead of a live one (a ROS 1 bag, or a
rosbag2 folder of the ROS 2 launcher's ``record:=true``; ``lab.bag_runs``), ``/control/error`` timed by its
receipt in ROS time as the live recorder times it::

    tools/env.sh python -m tutorial_controller.lab.demo --record /tmp/runs pid
    tools/env.sh python -m tutorial_controller.lab.demo --bag /tmp/runs/pid.bag --out /tmp/from_bag pid

Other experiments plug in by appending to ``EXPERIMENTS`` (label, launch file, setpoints, hold s).
"""
import argparse
import json
import os
import sys
import threading
from xmlrpc.client import ServerProxy

from tutorial_controller.resources import output_dir
from tutorial_controller.lab.processes import RosSession, start_launch, stop_process, wait_until
from tutorial_controller.lab.servo_experiment import (EXPERIMENTS, READY_S, SETTLING_BAND, SETTLING_MIN_BAND,
                                                     EncoderWatch, converged)


class ErrorRecorder(object):
    """Records /control/error as (ROS time s, setpoint, position, error)."""

    def __init__(self):
        import rospy
        from geometry_msgs.msg import Vector3
        self._lock = threading.Lock()
        self.samples = []
        self._sub = rospy.Subscriber('/control/error', Vector3, self._on_error, queue_size=1000)

    def _on_error(self, msg):
        import rospy
        with self._lock:
            self.samples.append((rospy.get_rostime().to_sec(), msg.x, msg.y, msg.z))

    def take(self):
        with self._lock:
            samples, self.samples = self.samples, []
        return samples

    def close(self):
        self._sub.unregister()


def plot(samples, title, path):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    t0 = samples[0][0]
    times = [s[0] - t0 for s in samples]
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(9, 6))
    top.plot(times, [s[1] for s in samples], label='setpoint /control/error/x')
    top.plot(times, [s[2] for s in samples], label='position /control/error/y')
    top.set_ylabel('angle (rad)')
    top.legend(loc='best')
    top.set_title(title)
    bottom.plot(times, [s[3] for s in samples], color='tab:red', label='error /control/error/z')
    bottom.set_xlabel('simulated time (s)')
    bottom.set_ylabel('error (rad)')
    bottom.legend(loc='best')
    for axis in (top, bottom):
        axis.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def recorder_reads(topic):
    """Whether rosbag record (node ``/record_*``) has its connection to ``topic``'s publisher: a message the
    publisher sends before it is not in the bag. Asked of the publisher node itself (its bus info)."""
    import rosgraph
    master = rosgraph.Master('/demo')
    publishers = [nodes for name, nodes in master.getSystemState()[0] if name == topic]
    for node in (publishers[0] if publishers else []):
        _, _, connections = ServerProxy(master.lookupNode(node)).getBusInfo('/demo')
        if any(c[4] == topic and c[2] == 'o' and str(c[1]).startswith('/record_') for c in connections):
            return True
    return False


def run_servo_experiment(launch_file, setpoints, hold_s, label, out_dir, real_time_factor=1.0, bag=None):
    """Runs one experiment (see the module docstring) in an initialised RosSession, recording the bag
    ``bag`` too when given; returns its report."""
    import rospy
    from std_msgs.msg import Float64
    rtf = real_time_factor if real_time_factor > 0 else 50.0   # for the driver's patience only
    record = {'record': 'true', 'bag': os.path.abspath(bag)} if bag else {}
    launch = start_launch(launch_file, real_time_factor='%g' % real_time_factor, **record)
    recorder = ErrorRecorder()
    encoder = EncoderWatch()
    cmd_pos = rospy.Publisher('/cmd_pos', Float64, queue_size=10)
    try:
        # the client, and rosbag record too when recording (it records /cmd_pos): the bag from the first set-point
        readers = 2 if bag else 1
        if not wait_until(lambda: cmd_pos.get_num_connections() >= readers, 90.0):
            raise RuntimeError('%s: no client subscribed to /cmd_pos (log: ~/.ros/log/latest)' % launch_file)
        if bag and not wait_until(lambda: recorder_reads('/control/error'), 90.0):
            raise RuntimeError('%s: rosbag record never connected to /control/error' % launch_file)
        # A server rightly aborts a goal that comes before it has heard the encoder, and this node's clock
        # shows the previous experiment's time until the new simulator's /clock arrives: start once the
        # new simulator has run READY_S with everyone connected.
        if not encoder.wait_running(READY_S, hold_s / rtf * 5 + 30):
            raise RuntimeError('%s: no encoder readings for %g s of simulated time' % (launch_file, READY_S))
        for setpoint in setpoints:
            start = rospy.get_rostime().to_sec()
            cmd_pos.publish(Float64(setpoint))
            if not wait_until(lambda: rospy.get_rostime().to_sec() >= start + hold_s, hold_s / rtf * 5 + 30):
                raise RuntimeError('%s: simulated time stalled at %.2f s' % (
                    launch_file, rospy.get_rostime().to_sec()))
    finally:
        cmd_pos.unregister()
        encoder.close()
        stop_process(launch)
        recorder.close()
    samples = recorder.take()
    if not samples:
        raise RuntimeError('%s: nothing recorded on /control/error' % launch_file)
    return report(samples, launch_file, setpoints, hold_s, label, out_dir, real_time_factor,
                  bag=os.path.abspath(bag) if bag else None)


def report(samples, launch_file, setpoints, hold_s, label, out_dir, real_time_factor, bag=None, source='live'):
    """The figures of one run from its /control/error samples (live or from a bag): the per-step metrics,
    ``<label>.png`` and ``<label>_metrics.json`` in ``out_dir``; the report printed and returned."""
    from tutorial_controller.dashboard.step_metrics import format_table, split_steps, step_metrics
    steps = [step_metrics(times, positions, start, setpoint, SETTLING_BAND, SETTLING_MIN_BAND)
             for setpoint, times, positions, start in split_steps([s[:3] for s in samples])]
    os.makedirs(out_dir, exist_ok=True)
    png = os.path.join(out_dir, '%s.png' % label)
    plot(samples, '%s: %s, setpoints %s rad' % (label, launch_file, list(setpoints)), png)
    figures = {'label': label, 'launch_file': launch_file, 'setpoints': list(setpoints), 'hold_s': hold_s,
               'real_time_factor': real_time_factor, 'png': png, 'steps': steps, 'source': source,
               'bag': bag, 'samples': len(samples),
               'converged': len(steps) == len(setpoints) and all(converged(m) for m in steps)}
    with open(os.path.join(out_dir, '%s_metrics.json' % label), 'w') as out:
        json.dump(figures, out, indent=2)
    print('\n== %s (%s, %s), settling band %g %% of the step (>= %g rad)' % (
        label, launch_file, source, SETTLING_BAND * 100, SETTLING_MIN_BAND))
    print(format_table(steps))
    print('plot: %s\n%s' % (png, 'converged' if figures['converged'] else 'DID NOT CONVERGE'))
    return figures


def from_bag(bag, label, out_dir):
    """The figures of experiment ``label`` from its recorded bag (``lab.bag_runs``), no ROS running."""
    from tutorial_controller.lab import bag_runs
    _, launch_file, setpoints, hold_s = next(e for e in EXPERIMENTS if e[0] == label)
    samples = bag_runs.error_samples(bag)
    if not samples:
        raise RuntimeError('%s: no /control/error in the bag' % bag)
    return report(samples, launch_file, setpoints, hold_s, label, out_dir, None, bag=os.path.abspath(bag),
                  source='bag %s' % os.path.basename(os.path.normpath(bag)))


def main(argv=None):
    import rospy
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('labels', nargs='*', help='experiments to run (default: all)')
    parser.add_argument('--rtf', type=float, default=1.0, help='simulator real-time factor (0: flat out)')
    parser.add_argument('--out', default=output_dir('demo'))
    parser.add_argument('--hold', type=float, default=None, help='simulated s per set-point (default: the experiment\'s)')
    parser.add_argument('--record', metavar='DIR', help='record each live run into DIR/<label>.bag too')
    parser.add_argument('--bag', help='the figures of a recorded run (ROS 1 bag or rosbag2 folder) of one label')
    args = parser.parse_args(rospy.myargv(argv if argv is not None else sys.argv)[1:])
    chosen = [e for e in EXPERIMENTS if not args.labels or e[0] in args.labels]
    if not chosen:
        parser.error('no experiment named %s; known: %s' % (args.labels, [e[0] for e in EXPERIMENTS]))
    if args.bag:
        if len(chosen) != 1:
            parser.error('--bag: name the one experiment the bag recorded')
        try:
            sys.exit(0 if from_bag(args.bag, chosen[0][0], args.out)['converged'] else 1)
        except (RuntimeError, OSError) as error:
            sys.exit('demo: %s' % error)
    if args.record:
        os.makedirs(args.record, exist_ok=True)
    master = RosSession('demo')
    ok = True
    try:
        for label, launch_file, setpoints, hold_s in chosen:
            bag = os.path.join(args.record, label + '.bag') if args.record else None
            ok = run_servo_experiment(launch_file, setpoints, args.hold or hold_s, label, args.out, args.rtf,
                                      bag)['converged'] and ok
    except RuntimeError as error:
        print('demo: %s' % error, file=sys.stderr)
        ok = False
    finally:
        rospy.signal_shutdown('demo done')
        master.stop()
    sys.exit(0 if ok else 1)
