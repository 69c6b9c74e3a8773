"""The chapter's ControllerClient on rclpy, generalised as ``ros1.goal_client`` is on rospy: each message on a
topic becomes a goal of an action, which preempts the one before; the chapter's lines
(``control.client_lines``) are written by a thread of their own, not in the executor's.

``run_client(node_name, action_name, action_type, topic, msg_class, goal_from, feedback_text, argv)`` is a
client node's whole ``main()``: ``goal_from(msg)`` gives (goal, None) or (None, why the message cannot
become a goal), ``feedback_text(feedback)`` the feedback line. As actionlib's SimpleActionClient does, the
client follows its newest goal only: a goal replaced by a newer one says nothing more.

It keeps up with its topic, or skips to the newest set-point: every message is looked at (a refused one is
said), and one goal request is in flight at a time; a goal that comes while one is unanswered waits (only
the newest), and goes out when the answer comes, preempting at the server the goal just answered. So after
a burst the server runs the burst's last set-point within a request's round trip, never a backlog of stale
ones. The action's services keep every request and answer (``qos.action_client_qos``), and before its
first goal the client waits until the server has answered it once (``wait_for_answers``): the server's
side of DDS matches the client after the client's side does, and an answer written before then is lost.

What differs from ROS 1: a ROS 2 result carries no status text, so "Finished in state [...]" names the
state only (the server's log line gives the reason); the active line comes when the server accepts the goal
(it is taken within one control period); ``~feedback_log_period`` runs on the node's clock (wall time
unless ``use_sim_time``); a goal the server has not answered within ``ANSWER_WAIT_S`` is sent once more
(with the newest set-point).

``send_goal(client, goal, executor)`` is the same once-more send for a program that waits for the answer
on a thread other than the executor's, and ``result_async(executor, handle)`` / ``cancel_async(executor,
handle)`` a goal's result / cancel for such a thread: each request is made on the executor's thread
(``on_executor``), because rclpy 7.1 registers a request's future only after sending the request, so an
answer taken by the executor in between is dropped as "unexpected" and the future never completes.

:ROS Parameters:
    ``~feedback_log_period`` (float, 1.0): s between feedback log lines (of every client node it runs).
"""
import functools
import threading
import time
import uuid

from action_msgs.msg import GoalStatus
from rclpy.action import ActionClient
from rclpy.action.client import ClientGoalHandle
from rclpy.clock import Clock, ClockType
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.task import Future
from unique_identifier_msgs.msg import UUID

from tutorial_controller.control.client_lines import CLIENT_PARAMS, SHUTDOWN_LOG_S, ClientLines
from tutorial_controller.control.log_lines import LineWriter
from tutorial_controller.params import ParamError
from tutorial_controller.ros2.node import (bad_parameter, exit_now, finish, running, spin_in_background, start,
                                           wait_until_stopped)
from tutorial_controller.ros2 import qos
from tutorial_controller.ros2.params import declare


SERVER_WAIT_S = 5.0   # wall s between the "still waiting" lines
# Wall s for a goal's answer before it is sent once more: a request written before the server's side of DDS
# has matched the client's writer is lost (the client's server_is_ready sees its own side of the match only).
# Sent again it is a new goal, which replaces the first at the server if that one comes after all.
ANSWER_WAIT_S = 2.0
# Messages of the topic kept unread: every one is looked at (a refused one is said), a burst costs no goal
# request each (one is in flight at a time, the newest waits).
TOPIC_DEPTH = 100
HANDSHAKE_WAIT_S = 0.25   # wall s for each handshake's answer
HANDSHAKE_TRIES = 40


def wait_for_answers(client, executor, tries=HANDSHAKE_TRIES, answer_wait=HANDSHAKE_WAIT_S):
    """True once the server has answered ``client`` (its answers reach it), after at most ``tries`` asks:
    a result request for a goal id nobody sent, which the server answers (STATUS_UNKNOWN) without touching
    its goals. ``executor`` spins the node of ``client`` on another thread; it asks (``result_async``)."""
    for _ in range(tries):
        probe = ClientGoalHandle(client, UUID(uuid=list(uuid.uuid4().bytes)), None)
        answered = threading.Event()
        result_async(executor, probe).add_done_callback(lambda _: answered.set())
        if answered.wait(answer_wait):
            return True
    return False


def send_goal(client, goal, executor, feedback_callback=None, answer_wait=ANSWER_WAIT_S, tries=2):
    """The goal handle once the server answered (accepted or not), or None after ``tries`` sends unanswered
    ``answer_wait`` wall s each. ``executor`` spins the node of ``client`` on another thread; it sends."""
    for _ in range(tries):
        answered = threading.Event()
        sent = on_executor(executor, lambda: client.send_goal_async(goal, feedback_callback=feedback_callback))
        sent.add_done_callback(lambda _: answered.set())
        if answered.wait(answer_wait):
            return sent.result()
    return None


def result_async(executor, handle):
    """``handle.get_result_async()`` asked from the thread of ``executor`` (``on_executor``)."""
    return on_executor(executor, handle.get_result_async)


def cancel_async(executor, handle):
    """``handle.cancel_goal_async()`` asked from the thread of ``executor`` (``on_executor``)."""
    return on_executor(executor, handle.cancel_goal_async)


def on_executor(executor, request):
    """A Future of the answer to ``request()`` (one of an action client's ``*_async`` calls), made on the
    thread of ``executor``, the one spinning the client's node: made on another thread while the executor
    spins, rclpy 7.1 may take the answer before it has registered the request, and drops it. A request
    that raises gives its error to the Future."""
    answer = Future()

    def passed_on(asked):
        if asked.exception() is not None:
            answer.set_exception(asked.exception())
        else:
            answer.set_result(asked.result())

    def ask():
        try:
            asked = request()
        except Exception as error:
            answer.set_exception(error)
            return
        asked.add_done_callback(passed_on)
    executor.create_task(ask)
    return answer


def state_names():
    return {value: name[len('STATUS_'):] for name, value in vars(GoalStatus).items() if name.startswith('STATUS_')}


class Ros2TopicGoalClient(object):
    def __init__(self, node, action_name, action_type, topic, msg_class, goal_from, feedback_text):
        self.node, self._topic, self._msg_class = node, topic, msg_class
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
        self._client = ActionClient(node, action_type, action_name, **qos.action_client_qos())
        self._newest = None       # the send-goal future of the newest goal sent
        self._in_flight = None    # (future, goal, wall ns sent) of the one request not answered yet
        self._waiting = None      # the newest goal that came while a request was in flight
        self._subscription = None
        self._answer_timer = node.create_timer(ANSWER_WAIT_S / 4, self._check_answer,
                                               clock=Clock(clock_type=ClockType.STEADY_TIME))

    # rclpy's logger takes one severity per call site
    def _info(self, text):
        self._logger.info(text)

    def _error(self, text):
        self._logger.error(text)

    def connect(self, running):
        """Waits for the server (saying so, as the chapter's client does) and its first answer, then takes
        the topic."""
        self._logger.info('%s Waiting For Server...' % self.node.get_name())
        while not (self._client.wait_for_server(timeout_sec=SERVER_WAIT_S) and wait_for_answers(self._client, self.node.executor)):
            if not running():
                return False
            self._logger.info('%s still waiting for action server %s' % (self.node.get_name(), self._action_name))
        self._logger.info('%s Got a Server...' % self.node.get_name())
        self._subscription = self.node.create_subscription(
            self._msg_class, self._topic, self._on_message, QoSProfile(depth=TOPIC_DEPTH, reliability=ReliabilityPolicy.RELIABLE))
        return True

    # --- the executor's thread: send, and hand the lines over ----------------------------------------
    def _on_message(self, msg):
        goal, problem = self._goal_from(msg)
        if problem:
            self._lines.refused(self.node.get_name(), problem)
            return
        if self._in_flight is None:
            self._send(goal)
        else:
            self._waiting = goal

    def _send(self, goal):
        mine = []   # the goal's own send future, for its feedback callback
        sent = self._client.send_goal_async(goal, feedback_callback=functools.partial(self._on_feedback, mine))
        mine.append(sent)
        self._newest = sent
        self._in_flight = (sent, goal, time.monotonic_ns())
        sent.add_done_callback(functools.partial(self._on_response, sent))

    def _check_answer(self):
        if self._in_flight is None:
            return
        sent, goal, sent_ns = self._in_flight
        if time.monotonic_ns() - sent_ns >= ANSWER_WAIT_S * 1e9:
            self._logger.warning('%s: no answer to the goal in %g s; sending it once more'
                                 % (self.node.get_name(), ANSWER_WAIT_S))
            newer, self._waiting = self._waiting, None
            self._send(goal if newer is None else newer)

    def _on_response(self, sent, future):
        if self._in_flight is not None and self._in_flight[0] is sent:
            self._in_flight = None
        if sent is not self._newest:
            return
        if self._waiting is not None:   # a newer set-point came meanwhile: it preempts this goal
            newer, self._waiting = self._waiting, None
            self._send(newer)
            return
        handle = future.result()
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


def run_client(node_name, action_name, action_type, topic, msg_class, goal_from, feedback_text, argv=None):
    node = start(node_name, argv)
    try:
        client = Ros2TopicGoalClient(node, action_name, action_type, topic, msg_class, goal_from, feedback_text)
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
