"""The rclpy adapter of the goal lifecycle: one preemptible ROS 2 action server for every controller of the
package, as ``ros1.control_server`` is on rospy's actionlib.

``Ros2ControlServer(node, action_name, action_type, controller, send, settings, waiter, ready_text,
take_readings)`` serves ``controller`` (a ``control.controller.Controller``) on an ``rclpy.action.ActionServer``;
``send(command)`` publishes a command the controller returned (the safe one included); ``waiter`` is the step
waiter made first by ``clock_feed.step_waiter`` (the controller's clock is its ``time_s``); ``take_readings()``
takes the sensors the control thread reads itself (``clock_feed.sensor_reader``) before each step. The rules are the pure
``control.lifecycle.GoalLifecycle``'s and the control thread is the pure ``control.control_loop.ControlLoop``,
both shared with the rospy server; this module builds them and translates (``RclpyTransport``). ROS 2
actions have no SimpleActionServer, so the chapter's policy is the lifecycle's:

- the goal callback (the executor's thread) accepts a goal, or REJECTS one the controller's ``validate``
  (pure: safe on this thread) refuses, with the reason in a log line: a bad goal never reaches the running
  one (on ROS 1 the lifecycle takes it, ends the running goal and then aborts it);
- the accepted callback and the cancel callback only hand the goal to the loop, which wakes the control
  thread; it runs every event through the lifecycle and hands its actions to the transport: a goal taken is
  executed (ACCEPTED -> EXECUTING), its feedback published, its end set on its handle;
- the execute callback is a coroutine on the executor that awaits the goal's result, which the control
  thread sets when the lifecycle ends the goal, after its terminal state: SUCCEEDED, ABORTED, or CANCELED
  when a client asked for it. A goal PREEMPTED by a newer one, or a waiting one replaced, ends ABORTED (ROS
  2's CANCELED needs a cancel request, as in nav2's single-goal servers). ROS 2 results carry no text: every
  end is logged with its reason (the lifecycle's log lines, off the control thread), and the result's ``ok``
  is true on success only;
- a cancel is handed to the lifecycle once rclpy has moved the goal to CANCELING (it does so after the
  cancel callback returns), so that the end it causes may be CANCELED;
- ROS 2 goals carry no client stamp: they are ordered as this server accepted them.

The control thread is woken when ROS time reaches the next step, when an event comes, and every
``LIVENESS_POLL_S`` wall s while a goal runs. rclpy publishes the goal status itself, at every transition.
At ``stop()`` the active goal ends ABORTED, the safe command goes out, and the clients get their results
before the node ends.
"""
import threading
import time

from action_msgs.msg import GoalStatus
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.parameter import Parameter
from rclpy.task import Future

from tutorial_controller.control.control_loop import ControlLoop
from tutorial_controller.control.lifecycle import GoalLifecycle, Outcome, describe
from tutorial_controller.control.log_lines import LogLines
from tutorial_controller.control.transport import Transport
from tutorial_controller.ros2 import qos
from tutorial_controller.ros2.node import (bad_parameter, exit_now, finish, spin_in_background, start, use_realtime,
                                           use_sim_time, wait_until_stopped)


SHUTDOWN_RESULTS_S = 0.5   # wall s the stop waits for the clients' results and the goal-end lines


def describe_goal(goal):
    """A goal message as log lines show it: its fields' values."""
    values = [getattr(goal, name) for name in goal.get_fields_and_field_types()]
    return describe(values[0] if len(values) == 1 else tuple(values))


class _Goal(object):
    """An accepted goal: its handle, the result the execute coroutine awaits, whether it was executed."""
    __slots__ = ('handle', 'result', 'executed')

    def __init__(self, handle, result):
        self.handle, self.result, self.executed = handle, result, False


class RclpyTransport(Transport):
    """The lifecycle's actions on rclpy's goal handles (``_Goal``s); log lines through ``LogLines``."""

    def __init__(self, action_type, send, lines, warning, take_readings):
        self._action_type = action_type
        self.send = send
        self.take_readings = take_readings
        self._lines = lines
        self._warning = warning

    def ready(self, event):
        """A cancel waits until rclpy has moved its goal to CANCELING (or the goal has ended)."""
        if event[0] != 'cancel':
            return True
        return event[2].handle.status not in (GoalStatus.STATUS_ACCEPTED, GoalStatus.STATUS_EXECUTING)

    def time_jumped(self, now_ns):
        self._lines.put(self._warning, 'ROS time moved backwards to %.3f s' % (now_ns / 1e9))

    def log(self, kind, error, text):
        self._lines.line(kind, error, text)

    def feedback(self, goal, payload):
        goal.handle.publish_feedback(self._action_type.Feedback(**payload))

    def accept(self, goal):
        if not goal.executed:
            goal.executed = True
            goal.handle.execute()   # ACCEPTED -> EXECUTING (CANCELING stays); the execute coroutine is scheduled

    def end(self, goal, outcome, reason):
        self.accept(goal)   # a goal ended before it ran is executed first: its coroutine returns the result
        handle = goal.handle
        try:
            if outcome is Outcome.SUCCEEDED:
                handle.succeed()
            elif outcome is Outcome.CANCELED and handle.is_cancel_requested:
                handle.canceled()
            else:   # aborted, preempted by a new goal, or replaced while it waited
                handle.abort()
        except Exception as error:   # a transition rclpy refuses leaves the goal to its executor's abort
            self._lines.line('end', True, 'goal end %s not set: %s' % (outcome.value, error))
        goal.result.set_result(self._action_type.Result(ok=outcome is Outcome.SUCCEEDED))


class Ros2ControlServer(object):
    """See the module docstring. ``ready_text``: what the ready line says of the server."""

    def __init__(self, node, action_name, action_type, controller, send, settings, waiter, ready_text='',
                 take_readings=lambda: None):
        self.node, self.action_name, self.controller = node, action_name, controller
        self._logger = node.get_logger()
        self._ready_text = ready_text or '%.0f Hz' % settings['rate']
        self._realtime_priority = settings['realtime_priority']
        period_ns = int(round(1e9 / settings['rate']))
        controller.readings.pace_from(waiter.pace)
        self._lines = LogLines('%s_log' % action_name, self._write_line)
        lifecycle = GoalLifecycle(controller, controller.readings, period_ns, settings['liveness_timeout'],
                                  describe_goal)
        transport = RclpyTransport(action_type, send, self._lines, self._warning, take_readings)
        self.loop = ControlLoop(lifecycle, waiter, transport, settings['liveness_timeout'])
        self.lock = self.loop.lock
        self._goals = {}           # goal id (bytes) -> _Goal, until its execute coroutine returns
        self._goals_done = threading.Condition()
        self._stopping = False
        self._server = ActionServer(node, action_type, action_name, self._execute,
                                    goal_callback=self._on_goal_request, handle_accepted_callback=self._on_accepted,
                                    cancel_callback=self._on_cancel, **qos.action_server_qos())
        self._thread = threading.Thread(target=self.loop.run, args=(lambda: not self._stopping,),
                                        name='%s_loop' % action_name, daemon=True)

    def log_line(self, level, text):
        """A line (``level``: 'info', 'warning', 'error') written off the caller's thread."""
        self._lines.put(getattr(self, '_' + level), text)

    def start(self):
        """Once the node spins (its executor runs the action server)."""
        self._lines.start()
        if self._realtime_priority:   # every thread so far; the control thread, started next, inherits it
            use_realtime(self.node, self._realtime_priority)
        self._thread.start()
        self._logger.info('action %s ready (%s)' % (self.action_name, self._ready_text))

    def stop(self):
        """Ends the goals (ABORTED "server shutting down", the safe command), then waits up to
        ``SHUTDOWN_RESULTS_S`` for their results to reach the clients and the last lines to be written."""
        self.loop.shut_down()
        self._lines.flush(SHUTDOWN_RESULTS_S)
        self._stopping = True
        with self._goals_done:   # the executor thread returns the results
            self._goals_done.wait_for(lambda: not self._goals, SHUTDOWN_RESULTS_S)
        sent = threading.Event()   # the executor runs its tasks in order: the results' replies come first
        self.node.executor.create_task(sent.set)
        sent.wait(SHUTDOWN_RESULTS_S)
        self._thread.join(SHUTDOWN_RESULTS_S)

    # --- the executor's thread: accept or reject, hand over ------------------------------------------
    def _on_goal_request(self, goal):
        if self.loop.lifecycle.shutting_down:
            problem = 'server shutting down'
        else:
            try:
                problem = self.controller.validate(goal)   # pure: the node's settings and the goal only
            except Exception as error:
                problem = '%s: %s' % (self.controller.failure_text, error)
        if problem:
            self._lines.line('rejected', True, 'goal %s rejected: %s' % (describe_goal(goal), problem))
            return GoalResponse.REJECT
        return GoalResponse.ACCEPT

    def _on_accepted(self, handle):
        result = Future(executor=self.node.executor)
        result.add_done_callback(lambda _: None)   # so that setting it wakes the executor for the coroutine
        goal = _Goal(handle, result)
        key = bytes(handle.goal_id.uuid)
        self._goals[key] = goal
        self.loop.goal(key, goal, handle.request, time.monotonic_ns())

    def _on_cancel(self, handle):
        goal = self._goals.get(bytes(handle.goal_id.uuid))
        if goal is None:
            return CancelResponse.REJECT
        self.loop.cancel(bytes(handle.goal_id.uuid), goal)
        return CancelResponse.ACCEPT

    async def _execute(self, handle):
        key = bytes(handle.goal_id.uuid)
        try:
            return await self._goals[key].result
        finally:
            with self._goals_done:
                self._goals.pop(key, None)
                self._goals_done.notify_all()

    # rclpy's logger takes one severity per call site: one writer per severity
    def _write_line(self, error, text):
        (self._error if error else self._info)(text)

    def _info(self, text):
        self._logger.info(text)

    def _warning(self, text):
        self._logger.warning(text)

    def _error(self, text):
        self._logger.error(text)


def run_server(node_name, build, argv=None):
    """The ``main()`` of a control server node on rclpy: start, read ``use_sim_time`` (then set it back to
    false on the node: ``ros2.clock_feed``), ``build(node, use_sim_time)`` the server (a ValueError,
    ParamError included, is a parameter it cannot run with: one FATAL line, exit 2), spin, start it, and
    on SIGINT/SIGTERM stop it (the goals end, the safe command goes out) and end the node."""
    node = start(node_name, argv)
    sim_time = use_sim_time(node)
    if sim_time:
        node.set_parameters([Parameter('use_sim_time', value=False)])
    try:
        server = build(node, sim_time)
    except ValueError as error:
        bad_parameter(node, error)
    spin_in_background(node)
    server.start()
    try:
        wait_until_stopped(node)
    finally:
        server.stop()
        finish(node)
    exit_now()
