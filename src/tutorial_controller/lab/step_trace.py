"""The chapter's servo steps on ROS 1, recorded for a side-by-side comparison (``lab.step_compare``)::

    tools/env.sh python -m tutorial_controller.lab.step_trace tutorial.launch --rtf 4 --hold 6 --out pid_ros1.json

A private master, the launch file headless on sim time, its client on ``/cmd_pos``: each set-point is sent
when the simulator's time reaches ``step_compare.setpoint_times``; recorded are the encoder's readings, the
server's first control step of each goal (the stamp of its first action feedback) and /control/error.
``--record BAG`` records the run into the ROS 1 bag BAG as well (the launch file's ``record:=true``);
``--bag BAG`` makes the trace from a recorded run instead, a ROS 1 bag or a rosbag2 folder
(``lab.bag_runs.step_trace``; no ROS running)::

    tools/env.sh python -m tutorial_controller.lab.step_trace tutorial.launch --bag /tmp/pid.bag --hold 6 --out pid_bag.json
"""
import argparse
import json
import os
import sys
import threading

from tutorial_controller.lab.processes import RosSession, start_launch, stop_process, wait_until
from tutorial_controller.lab.servo_experiment import PID_SETPOINTS
from tutorial_controller.lab.step_compare import drive

ACTIONS = {'tutorial.launch': ('pid_control', 'TutorialActionFeedback'),
           'fuzzycontrol.launch': ('fuzzy_control', 'FuzzyControlActionFeedback')}


def record(launch_file, setpoints, hold_s, rtf, clock_rate=None, bag=None):
    import rospy
    from geometry_msgs.msg import Vector3
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64
    from tutorial_controller import msg as action_msgs
    action, feedback_kind = ACTIONS[launch_file]
    lock = threading.Lock()
    encoder, errors, firsts, goals = [], [], {}, {}

    def on_encoder(m):
        with lock:
            encoder.append((m.header.stamp.to_sec(), m.position[0]))

    def on_error(m):
        with lock:
            errors.append((rospy.get_rostime().to_sec(), m.x, m.y, m.z))

    def on_feedback(m):
        with lock:
            firsts.setdefault(m.status.goal_id.id, m.header.stamp.to_sec())

    def on_goal(m):
        with lock:
            goals[m.goal_id.id] = m.goal.position
    subs = [rospy.Subscriber('/sensor/encoder/servo', JointState, on_encoder, queue_size=1000),
            rospy.Subscriber('/control/error', Vector3, on_error, queue_size=1000),
            rospy.Subscriber('/%s/feedback' % action, getattr(action_msgs, feedback_kind), on_feedback, queue_size=1000),
            rospy.Subscriber('/%s/goal' % action, getattr(action_msgs, feedback_kind.replace('Feedback', 'Goal')),
                             on_goal, queue_size=1000)]
    launch = start_launch(launch_file, real_time_factor='%g' % rtf,
                          **dict({'clock_rate': '%g' % clock_rate} if clock_rate else {},
                                 **({'record': 'true', 'bag': os.path.abspath(bag)} if bag else {})))
    cmd_pos = rospy.Publisher('/cmd_pos', Float64, queue_size=10)
    patience = hold_s / rtf * 5 + 60

    def sim_now():
        with lock:
            return encoder[-1][0] if encoder else -1.0
    try:
        if not wait_until(lambda: cmd_pos.get_num_connections() > 0, 90.0):
            raise RuntimeError('%s: no client on /cmd_pos' % launch_file)
        def running(setpoint):
            with lock:
                return any(x == setpoint for _, x, _, _ in errors)
        drive(setpoints, hold_s, sim_now, lambda value: cmd_pos.publish(Float64(value)), running, patience,
              launch_file)
    finally:
        for sub in subs:
            sub.unregister()
        cmd_pos.unregister()
        stop_process(launch)
    with lock:   # the steps' goals, the warm-up's left out
        starts = sorted(stamp for goal, stamp in firsts.items() if goals.get(goal) in setpoints)
    return {'middleware': 'ROS 1', 'launch': launch_file, 'setpoints': list(setpoints), 'hold_s': hold_s,
            'real_time_factor': rtf, 'encoder': encoder, 'starts': starts, 'errors': errors}


def main(argv=None):
    import rospy
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('launch_file', choices=sorted(ACTIONS))
    parser.add_argument('--rtf', type=float, default=4.0)
    parser.add_argument('--hold', type=float, default=6.0)
    parser.add_argument('--out', required=True)
    parser.add_argument('--clock-rate', type=float, default=None, help='/clock messages per simulated s')
    parser.add_argument('--record', metavar='BAG', help='record the run into this ROS 1 bag too')
    parser.add_argument('--bag', help='the trace of a recorded run (ROS 1 bag or rosbag2 folder) instead')
    args = parser.parse_args(argv if argv is not None else sys.argv[1:])
    if args.bag:
        from tutorial_controller.lab.bag_runs import step_trace
        trace = step_trace(args.bag, PID_SETPOINTS, args.hold, args.launch_file)
    else:
        ros = RosSession('step_trace')
        try:
            trace = record(args.launch_file, PID_SETPOINTS, args.hold, args.rtf, args.clock_rate, args.record)
        finally:
            rospy.signal_shutdown('step trace done')
            ros.stop()
    with open(args.out, 'w') as out:
        json.dump(trace, out)
    print('step_trace: %d readings, %d goal starts -> %s' % (len(trace['encoder']), len(trace['starts']), args.out))


if __name__ == '__main__':
    main()
