"""The chapter's ControllerClient on rclpy, generalised as ``ros1.goal_client`` is on rospy: each message on a
topic becomes a goal of an action, which preempts the one before; the chapter's lines
(``control.client_lines``) are written by a thread of their own, not in the executor's.

``run_client(node_name, action_name, action_type, topic, msg_class, goal_from, feedback_text, argv)`` is a
client node's whole ``main()``: ``goal_from(msg)`` gives (goal, None) or (None, why the message cannot
become a goal), ``feedback_text(feedback)`` the feedback line. As actionlib's SimpleActionClient does, the
client follows its newest goal only: a goal replaced by a newer one says nothing more.

What differs from ROS 1: a ROS 2 result carries no status text, so "Finished in state [...]" names the
state only (the server's log line gives the reason); the active line comes when the server accepts the goal
(it is taken within one control period); ``~feedback_log_period`` runs on the node's clock (wall time
unless ``use_sim_time``); a goal the server has not answered within ``ANSWER_WAIT_S`` is sent once more.

``send_goal(client, goal)`` is the same once-more send for a program that waits for the answer.

:ROS Parameters:
    ``~feedback_log_period`` (float, 1.0): s between feedback log lines (of every client node it runs).
"""
import functools
import threading
import time

from action_msgs.msg import GoalStatus
from rclpy.action import ActionClient
from rclpy.clock import Clock, ClockType
from rclpy.qos import QoSProfile, ReliabilityPolicy

from tutorial_controller.control.client_lines import CLIENT_PARAMS, SHUTDOWN_LOG_S, ClientLines
from tutorial_controller.control.log_lines import LineWriter
from tutorial_controller.params import ParamError
from tutorial_controller.ros2.node import (bad_parameter, exit_now, finish, running, spin_in_background, start,
                                           wait_until_stopped)
from tutorial_controller.ros2.params import declare


SERVER_WAIT_S = 5.0   # wall s between the "still waiting" lines
# Wall s for a goal's answer before it is sent once more: a request written before the server's side of DDS
# has matched the client's writer is lost (the client's server_is_ready sees its own side of the match only).
# Sent again it is a new goal, which replaces the first at the server if that one comes after all.
ANSWER_WAIT_S = 2.0


def send_goal(client, goal, feedback_callback=None, answer_wait=ANSWER_WAIT_S, tries=2):
    """The goal handle once the server answered (accepted or not), or None after ``tries`` sends unanswered
    ``answer_wait`` wall s each. The node of ``client`` must be spinning on another thread."""
    for _ in range(tries):
        answered = threading.Event()
        sent = client.send_goal_async(goal, feedback_callback=feedback_callback)
        sent.add_done_callback(lambda _: answered.set())
        if answered.wait(answer_wait):
            return sent.result()
    return None


def state_names():
    return {value: name[len('STATUS_'):] for name, value in vars(GoalStatus).items() if name.startswith('STATUS_')}


class Ros2TopicGoalClient(object):
    def __init__(self, node, action_name, action_type, topic, msg_class, goal_from, feedback_text, depth=100):
        self.node, self._topic, self._msg_class, self._depth = node, topic, msg_class, depth
        self._action_name = action_name
        self._goal_from, self._feedback_text = goal_from, feedback_text
        self._logger = node.get_logger()
        settings = declare(node, CLIENT_PARAMS)
        self.writer = LineWriter('%s log' % node.get_name())
        self.writer.start()
        clock = node.get_clock()
        self._lines = ClientLines(self.writer, self._info, self._error, settings['feedback_log_period'],
                                  clock=lambda: clock.now().nanoseconds / 1e9)
        self._states = state_names()
        self._client = ActionClient(node, action_type, action_name)
        self._newest = None   # the send-goal future of the newest goal
        self._unanswered = None   # (goal, wall ns sent) of the newest goal until its answer, if not yet resent
        self._subscription = None
        self._answer_timer = node.create_timer(ANSWER_WAIT_S / 4, self._check_answer,
                                               clock=Clock(clock_type=ClockType.STEADY_TIME))

    # rclpy's logger takes one severity per call site
    def _info(self, text):
        self._logger.info(text)

    def _error(self, text):
        self._logger.error(text)

    def connect(self, running):
        """Waits for the server (saying so, as the chapter's client does), then takes the topic."""
        self._logger.info('%s Waiting For Server...' % self.node.get_name())
        while not self._client.wait_for_server(timeout_sec=SERVER_WAIT_S):
            if not running():
                return False
            self._logger.info('%s still waiting for action server %s' % (self.node.get_name(), self._action_name))
        self._logger.info('%s Got a Server...' % self.node.get_name())
        self._subscription = self.node.create_subscription(
            self._msg_class, self._topic, self._on_message, QoSProfile(depth=self._depth, reliability=ReliabilityPolicy.RELIABLE))
        return True

    # --- the executor's thread: send, and hand the lines over ----------------------------------------
    def _on_message(self, msg):
        goal, problem = self._goal_from(msg)
        if problem:
            self._lines.refused(self.node.get_name(), problem)
            return
        self._send(goal)
        self._unanswered = (goal, time.monotonic_ns())

    def _send(self, goal):
        mine = []   # the goal's own send future, for its feedback callback
        sent = self._client.send_goal_async(goal, feedback_callback=functools.partial(self._on_feedback, mine))
        mine.append(sent)
        self._newest = sent
        sent.add_done_callback(functools.partial(self._on_response, sent))

    def _check_answer(self):
        if self._unanswered is None or self._newest.done():
            return
        goal, sent_ns = self._unanswered
        if time.monotonic_ns() - sent_ns >= ANSWER_WAIT_S * 1e9:
            self._unanswered = None
            self._logger.warning('%s: no answer to the goal in %g s; sending it once more'
                                 % (self.node.get_name(), ANSWER_WAIT_S))
            self._send(goal)

    def _on_response(self, sent, future):
        handle = future.result()
        if sent is not self._newest:
            return
        self._unanswered = None
        if not handle.accepted:
            self._lines.done('REJECTED', "the server's log says why", 0)
            return
        self._lines.active()
        handle.get_result_async().add_done_callback(functools.partial(self._on_result, sent))

    def _on_feedback(self, mine, message):
        if mine and mine[0] is self._newest:
            self._lines.feedback(lambda: self._feedback_text(message.feedback))

    def _on_result(self, sent, future):
        if sent is not self._newest:
            return
        response = future.result()
        self._lines.done(self._states.get(response.status, response.status), "the server's log says why",
                         response.result.ok)


def run_client(node_name, action_name, action_type, topic, msg_class, goal_from, feedback_text, argv=None, depth=100):
    node = start(node_name, argv)
    try:
        client = Ros2TopicGoalClient(node, action_name, action_type, topic, msg_class, goal_from, feedback_text, depth)
    except ParamError as error:
        bad_parameter(node, error)
    spin_in_background(node)
    try:
        if client.connect(running(node)):
            wait_until_stopped(node)
    finally:
        client.writer.flush(SHUTDOWN_LOG_S)
        finish(node)
    exit_now()
