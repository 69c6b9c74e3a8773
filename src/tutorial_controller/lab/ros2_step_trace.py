"""The chapter's servo steps on ROS 2, recorded as ``lab.step_trace`` records them on ROS 1 (the same
schedule and trace, ``lab.step_compare``)::

    tools/ros2_env.sh python -m tutorial_controller.lab.ros2_step_trace tutorial --rtf 4 --hold 6 --out pid_ros2.json

The scenario through the ROS 2 launcher (``ros2.launch``, its nodes' output to log files), set-points on
``/cmd_pos`` to its client. A ROS 2 action feedback carries no stamp, so the server's first control step of a
goal is read off its first /control/error with the new set-point: DDS gives the server's wall time of the
send, and the simulator's encoder readings, each with its sim-time stamp and its own send time, tell the
sim time then (interpolated between the two readings sent around it: the simulator sends each as its loop
reaches it; /clock, a thousand messages a simulated second, is more than this recorder could take).
``--record BAG`` records the run into the rosbag2 folder BAG as well (the launcher's ``record:=true``);
``lab.step_trace --bag BAG`` makes a trace from it.
"""
import argparse
import bisect
import json
import sys
import threading

from tutorial_controller.lab.step_compare import PID_SETPOINTS, drive, wait_until

SCENARIOS = {'tutorial': 'tutorial.launch', 'fuzzycontrol': 'fuzzycontrol.launch'}


def sim_time_at(sent, sent_ns):
    """The sim time (s) at wall time ``sent_ns``, interpolated in ``sent``: a sorted list of (sent ns, sim s)
    of the encoder's readings; None outside it."""
    i = bisect.bisect_right(sent, (sent_ns, float('inf')))
    if i == 0 or i >= len(sent):
        return None
    (w0, t0), (w1, t1) = sent[i - 1], sent[i]
    return t0 + (t1 - t0) * (sent_ns - w0) / (w1 - w0) if w1 > w0 else t1


def record(scenario, setpoints, hold_s, rtf, log_dir=None, clock_rate=None, bag=None):
    import rclpy
    from geometry_msgs.msg import Vector3
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64
    from tutorial_controller.ros2 import launch as ros2_launch, qos
    from tutorial_controller.ros2.node import Spinner
    rclpy.init(args=[])
    node = rclpy.create_node('step_trace')
    lock = threading.Lock()
    encoder, sent, errors = [], [], []
    deep = QoSProfile(depth=10000, reliability=ReliabilityPolicy.RELIABLE)

    def on_encoder(m, info):
        stamp = m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec
        with lock:
            encoder.append((stamp, m.position[0]))
            sent.append((info['source_timestamp'], stamp))

    def on_error(m, info):
        with lock:
            errors.append((info['source_timestamp'], m.x, m.y, m.z))
    node.create_subscription(JointState, '/sensor/encoder/servo', on_encoder, deep)
    node.create_subscription(Vector3, '/control/error', on_error, deep)
    cmd_pos = node.create_publisher(Float64, '/cmd_pos', qos.commands())
    spinner = Spinner(node)
    values = ros2_launch.arguments(scenario, ['real_time_factor:=%g' % rtf, 'output:=log']
                                   + (['clock_rate:=%g' % clock_rate] if clock_rate else [])
                                   + (['record:=true', 'bag:=%s' % bag] if bag else []))
    launch = ros2_launch.Launch(ros2_launch.SCENARIOS[scenario][2](values), 'log', log_dir)
    patience = hold_s / rtf * 5 + 60

    def sim_now():
        with lock:
            return encoder[-1][0] if encoder else -1.0

    try:
        if not wait_until(lambda: cmd_pos.get_subscription_count() > 0 and node.count_publishers('/control/error'), 90):
            raise RuntimeError('%s: no client on /cmd_pos' % scenario)
        # the recorder subscribes a topic once the graph shows its publisher: the steps start once it
        # listens to both topics a trace is made of (besides this node, and the server on the encoder)
        if bag and not wait_until(lambda: node.count_subscribers('/control/error') >= 2 and
                                  node.count_subscribers('/sensor/encoder/servo') >= 3, 90):
            raise RuntimeError('%s: the recorder never subscribed' % scenario)
        def running(setpoint):
            with lock:
                return any(x == setpoint for _, x, _, _ in errors)
        drive(setpoints, hold_s, sim_now, lambda value: cmd_pos.publish(Float64(data=float(value))), running,
              patience, scenario)
    finally:
        launch.stop()
        spinner.stop(timeout=2.0)
        node.destroy_node()
        rclpy.try_shutdown()
    sent.sort()
    timed = [(sim_time_at(sent, at), x, y, z) for at, x, y, z in sorted(errors)]
    starts, last = [], None
    for t, x, _, _ in timed:   # the steps' goals, the warm-up's left out
        if x != last and t is not None and x in setpoints:
            starts.append(t)
            last = x
    return {'middleware': 'ROS 2', 'launch': SCENARIOS[scenario], 'setpoints': list(setpoints), 'hold_s': hold_s,
            'real_time_factor': rtf, 'encoder': encoder, 'starts': starts,
            'errors': [e for e in timed if e[0] is not None]}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('scenario', choices=sorted(SCENARIOS))
    parser.add_argument('--rtf', type=float, default=4.0)
    parser.add_argument('--hold', type=float, default=6.0)
    parser.add_argument('--out', required=True)
    parser.add_argument('--log-dir', default=None, help="where the nodes' logs go")
    parser.add_argument('--clock-rate', type=float, default=None, help='/clock messages per simulated s')
    parser.add_argument('--record', metavar='BAG', help='record the run into this rosbag2 folder too')
    args = parser.parse_args(argv if argv is not None else sys.argv[1:])
    trace = record(args.scenario, PID_SETPOINTS, args.hold, args.rtf, args.log_dir, args.clock_rate, args.record)
    with open(args.out, 'w') as out:
        json.dump(trace, out)
    print('ros2_step_trace: %d readings, %d goal starts -> %s' % (len(trace['encoder']), len(trace['starts']),
                                                                 args.out))


if __name__ == '__main__':
    main()
