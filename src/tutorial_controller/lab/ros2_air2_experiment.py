"""The chapter's AIR-2 experiment (its Figs. 22-25) on ROS 2: the five set-points of ``lab.air2_evaluation``
through the rclpy server's ``air2_control``, the same evaluation, targets, table and plots as on ROS 1
(``lab.air2_experiment``)::

    tools/ros2_env.sh python -m tutorial_controller.lab.ros2_air2_experiment [--rtf 4] [--hold 20] [--out DIR]

The ROS 2 launcher's ``air2`` scenario (no client; ``sensor_timeout`` 2.0 as launch/air2_experiment.launch
sets it), the ground truth recorded with its stamps; the feedback (mode, phase) is filed under the sim time of
the latest ground truth heard (a ROS 2 feedback has no stamp). Exits 0 only when every target is met.
"""
import argparse
import sys
import threading
import time

from tutorial_controller.lab.air2_evaluation import chapter_setpoints, evaluate, write_outputs
from tutorial_controller.lab.step_compare import wait_until
from tutorial_controller.resources import output_dir

SPEED, TURN_RATE, SS_WINDOW = 0.05, 0.1, 5.0
TANK_RADIUS, WHEEL_RADIUS, DETACH_GAP = 7.5, 0.05, 0.01     # config/air2.yaml's, the experiment's defaults
STATUS = {2: 'EXECUTING', 4: 'SUCCEEDED', 5: 'CANCELED', 6: 'ABORTED'}


def warm_up(client, send_goal, result_async, executor, patience=60.0):
    """A goal of zero velocity until the server steps it (its first feedback), for the first set-point to
    preempt: a goal before the server's first readings aborts, and on a busy machine its subscriptions may
    match the simulator's writers seconds after this node's did."""
    from tutorial_controller_interfaces.action import MotionControl
    deadline = time.monotonic() + patience
    while True:
        stepping = threading.Event()
        handle = send_goal(client, MotionControl.Goal(), executor, feedback_callback=lambda _: stepping.set())
        if handle is None or not handle.accepted:
            raise RuntimeError('the warm-up goal was not accepted')
        ended = result_async(executor, handle)
        wait_until(lambda: stepping.is_set() or ended.done(), 30)
        if stepping.is_set():
            return
        if time.monotonic() > deadline:
            raise RuntimeError('the air2_control server had no readings for %.0f s' % patience)
        time.sleep(0.5)


def run(rtf, hold, log_dir=None, stall_timeout=20.0):
    import rclpy
    from nav_msgs.msg import Odometry
    from rclpy.action import ActionClient
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from tutorial_controller.ros2 import launch as ros2_launch
    from tutorial_controller.ros2.goal_client import cancel_async, result_async, send_goal
    from tutorial_controller.ros2.node import Spinner
    from tutorial_controller_interfaces.action import MotionControl
    rclpy.init(args=[])
    node = rclpy.create_node('air2_experiment')
    lock = threading.Lock()
    truth, odometry, feedback = [], [], []
    deep = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)

    def on_truth(m):
        t = m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec
        tw, p = m.twist.twist, m.pose.pose.position
        with lock:
            truth.append((t, (tw.linear.x, tw.linear.y, tw.angular.z), (p.x, p.y, p.z)))

    def on_odometry(m):
        tw = m.twist.twist
        with lock:
            odometry.append((m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec, (tw.linear.x, tw.linear.y, tw.angular.z)))

    def now():
        with lock:
            return truth[-1][0] if truth else -1.0
    node.create_subscription(Odometry, '/air2/ground_truth/odom', on_truth, deep)
    node.create_subscription(Odometry, '/air2/odom', on_odometry, deep)
    client = ActionClient(node, MotionControl, '/air2/air2_control')
    spinner = Spinner(node)
    values = ros2_launch.arguments('air2', ['real_time_factor:=%g' % rtf, 'client:=false', 'sensor_timeout:=2.0',
                                            'output:=log'])
    launch = ros2_launch.Launch(ros2_launch.SCENARIOS['air2'][2](values), 'log', log_dir)
    done = []
    try:
        if not (client.wait_for_server(timeout_sec=60) and wait_until(lambda: truth and odometry, 60)):
            raise RuntimeError('no air2_control server, ground truth or odometry within 60 s')
        ready = now() + 0.5
        if not wait_until(lambda: now() >= ready, stall_timeout):
            raise RuntimeError('the simulator stopped')
        warm_up(client, send_goal, result_async, spinner.executor)
        handle = None
        for index, (label, goal, mode) in enumerate(chapter_setpoints(SPEED, TURN_RATE)):
            start = now()

            def on_feedback(message, index=index):
                with lock:
                    at = truth[-1][0] if truth else 0.0
                    feedback.append((at, index, message.feedback.mode, message.feedback.phase))
            handle = send_goal(client, MotionControl.Goal(x_dot=goal[0], y_dot=goal[1], theta_dot=goal[2]),
                               spinner.executor, feedback_callback=on_feedback)
            if handle is None or not handle.accepted:
                raise RuntimeError('set-point %s not accepted' % label)
            heard, heard_at = len(truth), time.monotonic()
            while now() < start + hold:
                time.sleep(0.01)
                if len(truth) != heard:
                    heard, heard_at = len(truth), time.monotonic()
                elif time.monotonic() - heard_at > stall_timeout:
                    raise RuntimeError('no ground truth for %.0f wall s: the simulator stopped' % stall_timeout)
            ended_early = None if handle.status == 2 else '%s (the server log says why)' % STATUS.get(
                handle.status, handle.status)
            done.append((label, goal, mode, start, now(), ended_early))
        if handle is not None:
            cancel_async(spinner.executor, handle)
            time.sleep(0.2)
    finally:
        launch.stop()
        spinner.stop(timeout=2.0)
        node.destroy_node()
        rclpy.try_shutdown()
    with lock:
        truth, feedback, odometry = list(truth), list(feedback), list(odometry)
    rows = evaluate(done, truth, feedback, SS_WINDOW, WHEEL_RADIUS, TANK_RADIUS, DETACH_GAP)
    return rows, truth, odometry


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--rtf', type=float, default=4.0)
    parser.add_argument('--hold', type=float, default=20.0)
    parser.add_argument('--out', default=output_dir('air2_ros2'))
    parser.add_argument('--log-dir', default=None)
    args = parser.parse_args(argv if argv is not None else sys.argv[1:])
    rows, truth, odometry = run(args.rtf, args.hold, args.log_dir)
    met = write_outputs(rows, truth, odometry, args.out, TANK_RADIUS)
    return 0 if met else 1


if __name__ == '__main__':
    sys.exit(main())
