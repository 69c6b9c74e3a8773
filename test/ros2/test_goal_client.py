"""The chapter's client on rclpy (``ros2.servo.client``) sends a goal once more when the server has not
answered it within ``ANSWER_WAIT_S``, and only then. The server here is the test's own, whose first goal
answer comes late on purpose (a lost request looks the same from the client)."""
import time

from std_msgs.msg import Float64

from tutorial_controller.ros2.goal_client import ANSWER_WAIT_S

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
