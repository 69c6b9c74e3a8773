"""One client of the goal storm (test_goal_storm.py), a process of its own: ``count`` goals to the servo's
action sent as fast as rclpy sends them, from the executor's thread (every ``bad_every``-th a NaN, which the
server REJECTS), then every answer and every accepted goal's result awaited. It prints ``sent`` once the
goals are out, then one JSON line of what came back.

    python test/ros2/storm_client.py ACTION COUNT BAD_EVERY PATIENCE_S
"""
import json
import math
import sys
import threading
import time

import rclpy
from rclpy.action import ActionClient
from tutorial_controller_interfaces.action import Tutorial

from tutorial_controller.ros2 import qos
from tutorial_controller.ros2.goal_client import wait_for_answers
from tutorial_controller.ros2.node import Spinner

STATUS = {4: 'SUCCEEDED', 5: 'CANCELED', 6: 'ABORTED'}


def main(action, count, bad_every, patience):
    rclpy.init(args=[])
    node = rclpy.create_node('storm_client')
    spinner = Spinner(node)
    client = ActionClient(node, Tutorial, action, **qos.action_client_qos())
    report = {'sent': 0, 'answered': 0, 'accepted': 0, 'rejected': 0, 'ended': {}}
    lock, all_answered, all_ended = threading.Lock(), threading.Event(), threading.Event()
    pending = {'answers': count, 'results': None}

    def on_result(future):
        status = STATUS.get(future.result().status, str(future.result().status))
        with lock:
            report['ended'][status] = report['ended'].get(status, 0) + 1
            pending['results'] -= 1
            if pending['results'] == 0 and all_answered.is_set():
                all_ended.set()

    def on_answer(future):
        handle = future.result()
        with lock:
            report['answered'] += 1
            report['accepted' if handle.accepted else 'rejected'] += 1
            pending['answers'] -= 1
            if handle.accepted:
                pending['results'] = (pending['results'] or 0) + 1
                handle.get_result_async().add_done_callback(on_result)
            if pending['answers'] == 0:
                all_answered.set()
                if not pending['results']:
                    all_ended.set()

    try:
        if not (client.wait_for_server(timeout_sec=patience) and wait_for_answers(client, spinner.executor)):
            raise SystemExit('storm_client: no server %s' % action)
        start, all_sent = time.monotonic(), threading.Event()

        def send(k):   # on the executor's thread: rclpy 7.1 drops an answer that comes before it registered the request
            position = math.nan if bad_every and k % bad_every == bad_every - 1 else 0.5 * math.sin(k)
            client.send_goal_async(Tutorial.Goal(position=position)).add_done_callback(on_answer)
            report['sent'] += 1
            if report['sent'] == count:
                report['send_s'] = round(time.monotonic() - start, 3)
                all_sent.set()
        for k in range(count):   # one task each: the executor takes the answers between them
            spinner.executor.create_task(send, k)
        all_sent.wait(patience)
        print('sent', flush=True)
        all_answered.wait(patience)
        all_ended.wait(patience)
        report['done_s'] = round(time.monotonic() - start, 3)
    finally:
        with lock:
            print(json.dumps(report), flush=True)
        spinner.stop(timeout=2.0)
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main(sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4]))
