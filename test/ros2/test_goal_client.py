"""The chapter's client on rclpy (``ros2.servo.client``) sends a goal once more when the server has not
answered it within ``ANSWER_WAIT_S``, and only then. The server here is the test's own, whose first goal
answer comes late on purpose (a lost request looks the same from the client). A program's goal, result and
cancel requests are made on its executor's thread (``on_executor``), and a request that raises hands its
error to the future."""
import threading
import time

import pytest

from std_msgs.msg import Float64

from tutorial_controller.ros2.goal_client import ANSWER_WAIT_S, cancel_async, on_executor, result_async, send_goal

LATE_S = ANSWER_WAIT_S + 1.5   # the first answer's delay: past the client's wait, and its timer's period


def test_an_unanswered_goal_is_sent_once_more(nodes, probe):
    from rclpy.action import ActionServer, GoalResponse
    from tutorial_controller_interfaces.action import Tutorial
    requests = []   # (wall s, position) of every goal request the server took

    def on_goal(goal):
        requests.append((time.monotonic(), goal.position))
        if len(requests) == 1:
            time.sleep(LATE_S)   # the probe's executor thread: nothing else of the probe runs meanwhile
        return GoalResponse.ACCEPT

    def execute(handle):
        handle.succeed()
        return Tutorial.Result(ok=True)

    server = ActionServer(probe.node, Tutorial, 'pid_control', execute, goal_callback=on_goal)
    try:
        client = nodes('tutorial_controller.ros2.servo.client', args=['pid'])
        cmd_pos = probe.publisher(Float64, '/cmd_pos')
        probe.wait_for(lambda: cmd_pos.get_subscription_count() > 0, 60, "the client's /cmd_pos subscription")
        cmd_pos.publish(Float64(data=0.7))
        probe.wait_for(lambda: client.output().count('Finished in state [SUCCEEDED]') >= 1, 20, 'the goal to end')
        assert [position for _, position in requests] == [0.7, 0.7]
        assert client.output().count('sending it once more') == 1, client.output()

        cmd_pos.publish(Float64(data=-0.4))   # answered at once: sent once
        probe.wait_for(lambda: len(requests) == 3, 10, 'the second goal')
        time.sleep(ANSWER_WAIT_S * 2)   # a resend would have come by now
        assert [position for _, position in requests] == [0.7, 0.7, -0.4]
        assert client.output().count('sending it once more') == 1, client.output()
        assert client.output().count('Goal just went active') == 2, client.output()
    finally:
        server.destroy()


def test_a_programs_requests_are_made_on_the_executors_thread(probe):
    from rclpy.action import ActionClient, ActionServer, CancelResponse
    from rclpy.task import Future
    from tutorial_controller_interfaces.action import Tutorial
    cancel_asked = Future(executor=probe.node.executor)

    async def execute(handle):   # runs until a cancel comes (a coroutine: the executor runs on meanwhile)
        await cancel_asked
        if handle.is_cancel_requested:
            handle.canceled()
        else:
            handle.abort()
        return Tutorial.Result(ok=False)

    def on_cancel(_):
        cancel_asked.set_result(True)
        return CancelResponse.ACCEPT

    class ThreadRecordingClient(ActionClient):
        def send_goal_async(self, *args, **kwargs):
            sent_on.append(threading.get_ident())
            return super().send_goal_async(*args, **kwargs)
    sent_on = []
    server = ActionServer(probe.node, Tutorial, 'own_control', execute, cancel_callback=on_cancel)
    client = ThreadRecordingClient(probe.node, Tutorial, 'own_control')
    try:
        probe.wait_for(client.server_is_ready, 30, 'the own server')
        handle = send_goal(client, Tutorial.Goal(position=0.3), probe.node.executor)
        assert handle is not None and handle.accepted
        executor_thread = on_executor(probe.node.executor, lambda: _done(threading.get_ident()))
        probe.wait_for(executor_thread.done, 5, 'a task on the executor')
        assert sent_on == [executor_thread.result()] and sent_on[0] != threading.get_ident()
        canceled = cancel_async(probe.node.executor, handle)
        probe.wait_for(canceled.done, 10, 'the cancel answer')
        assert len(canceled.result().goals_canceling) == 1
        ended = result_async(probe.node.executor, handle)
        probe.wait_for(ended.done, 10, 'the result')
        assert ended.result().status == 5 and not ended.result().result.ok   # CANCELED
    finally:
        client.destroy()
        server.destroy()


def test_a_request_that_raises_hands_its_error_to_the_future(probe):
    failed = on_executor(probe.node.executor, lambda: 1 / 0)
    probe.wait_for(failed.done, 5, 'the failed request')
    with pytest.raises(ZeroDivisionError):
        failed.result()


def _done(value):
    from rclpy.task import Future
    future = Future()
    future.set_result(value)
    return future
