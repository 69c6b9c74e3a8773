"""The ROS 2 part of the multi-machine check (tools/multimachine.sh), run in the off-board namespace beside
the ROS 2 TutorialServer (``goal_tolerance`` set, so that a goal succeeds), the servo simulator in the robot's:
a goal succeeds across the link; a goal running when the link is cut for ``MM_CUT_S`` s ends ABORTED by the
server's liveness timeout (no /clock progress); the link back, a new goal succeeds. Prints one JSON object;
exit status 0 when all three held. The simulator's watchdog stop during the cut is judged from its own log
by multimachine.sh."""
import json
import os
import socket
import sys
import threading
import time

import rclpy
from rclpy.action import ActionClient
from tutorial_controller_interfaces.action import Tutorial

from tutorial_controller.ros2.goal_client import result_async, send_goal, state_names
from tutorial_controller.ros2.node import Spinner

CUT_S = float(os.environ.get('MM_CUT_S', '5'))
GOAL_S = 60.0    # wall s for a goal to end on a clean link


class Link(object):
    """The relay's control socket (``cut``, ``restore``)."""

    def __init__(self, path):
        self.path, self.own = path, '%s.ros2.%d' % (path, os.getpid())
        self.sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        self.sock.bind(self.own)
        self.sock.settimeout(5.0)

    def __call__(self, command):
        self.sock.sendto(command.encode(), self.path)
        return self.sock.recv(1024).decode()

    def close(self):
        self.sock.close()
        os.unlink(self.own)


def end_of(executor, handle, timeout):
    """(state name, wall s it took) of a goal, or (None, timeout)."""
    done = threading.Event()
    start = time.monotonic()
    future = result_async(executor, handle)
    future.add_done_callback(lambda _: done.set())
    if not done.wait(timeout):
        return None, timeout
    return state_names()[future.result().status], time.monotonic() - start


def main(relay_path):
    rclpy.init(args=[])
    node = rclpy.create_node('mm_ros2_driver')
    spinner = Spinner(node)
    link = Link(relay_path)
    client = ActionClient(node, Tutorial, 'pid_control')
    report = {'cut_s': CUT_S}
    try:
        if not client.wait_for_server(timeout_sec=60):
            raise RuntimeError('no action server pid_control')
        for attempt in range(5):   # a goal before the server's first reading across the link aborts
            handle = send_goal(client, Tutorial.Goal(position=0.5), spinner.executor)
            report['before_cut'], _ = (end_of(spinner.executor, handle, GOAL_S) if handle and handle.accepted
                                       else ('not accepted', 0))
            if report['before_cut'] != 'ABORTED':
                break
            time.sleep(1.0)
        handle = send_goal(client, Tutorial.Goal(position=2.0), spinner.executor)
        time.sleep(0.5)
        cut_at = time.monotonic()
        report['cut_at_wall'] = time.time()   # the simulator's log stamps are wall time
        link('cut')
        report['during_cut'], took = end_of(spinner.executor, handle, CUT_S)
        report['goal_ended_after_cut_s'] = round(time.monotonic() - cut_at, 3) if report['during_cut'] else None
        time.sleep(max(0.0, CUT_S - (time.monotonic() - cut_at)))
        link('restore')
        report['cut_wall_s'] = round(time.monotonic() - cut_at, 3)
        handle = None
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:   # discovery kept its matches (the lease outlives the cut)
            handle = send_goal(client, Tutorial.Goal(position=0.0), spinner.executor)
            state, _ = end_of(spinner.executor, handle, GOAL_S) if handle and handle.accepted else ('not accepted', 0)
            if state != 'ABORTED':
                break
            time.sleep(1.0)
        report['after_cut'] = state
    finally:
        link.close()
        spinner.stop()
        node.destroy_node()
        rclpy.try_shutdown()
    ok = report['before_cut'] == 'SUCCEEDED' and report['during_cut'] == 'ABORTED' and report['after_cut'] == 'SUCCEEDED'
    print(json.dumps(report))
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main(sys.argv[1]))
