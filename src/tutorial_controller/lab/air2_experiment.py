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
import os
import threading

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from nav_msgs.msg import Odometry

from tutorial_controller import params as P
from tutorial_controller.ros1.air2.server import ACTION_NAME
from tutorial_controller.lab.air2_evaluation import (AXES, DRIFT_LIMIT, SPIN_LIMIT, TARGET_SS_ERROR,  # noqa: F401
                                                     chapter_setpoints, evaluate, format_rows, plot, write_outputs)
from tutorial_controller.ros1.goal_client import STATE_NAMES
from tutorial_controller.ros1.node import init_node, read_private
from tutorial_controller.resources import output_dir, package_file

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
