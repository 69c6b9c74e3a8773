"""The rospy adapter of the goal lifecycle: one preemptible ActionLib server for every controller of the package.

``ControlServer(action_name, action_class, controller, send, settings, tuning)`` serves ``controller`` (a
``control.controller.Controller``: its four hooks are all a robot writes) on an ``actionlib.ActionServer``;
``send(command)`` publishes a command the controller returned (the safe one included). The rules (goals,
preemption within one control period, cancel, liveness, time jumps, terminal states with reasons) are the
pure ``control.lifecycle.GoalLifecycle``'s and the control thread is the pure ``control.control_loop.ControlLoop``;
this module builds them, in this order, and translates:

- actionlib's goal and cancel callbacks (its threads, under its lock) only hand the event to the loop, which
  wakes the control thread; the goal is the action's goal message, which the controller reads by its fields;
- the control thread runs every event through the lifecycle and hands its actions to ``ActionlibTransport``:
  a command through ``send``, a feedback payload (a dict of the feedback's fields) through the goal handle,
  a terminal state with its reason as the goal handle's, a log line through ``LogLines``. So every hook of
  the controller, the law's step included, runs in that one thread, under ``lock``, which a law's owner also
  takes to change it live (dynamic_reconfigure);
- the control thread is woken when ROS time reaches the next step (``clock_feed.step_waiter``), when an event
  comes, and every ``control_loop.LIVENESS_POLL_S`` wall s while a goal runs; the action status goes out from
  it too (``ActionStatus``);
- at shutdown the active goal ends ABORTED and the safe command goes out.

Params every server reads (``CONTROL_PARAMS``: ``control.server_params.SERVER_PARAMS`` and the tuning's,
documented in each node): ``~rate`` within [1, 1000] Hz, ``~liveness_timeout`` (wall s),
``~realtime_priority`` (0: normal scheduling; 1-99: every thread of the server on ``SCHED_RR``, see
``control.realtime``) and ``~transport_tuning`` (``ros1.tuning``).
"""
import threading

import actionlib
import rospy

from tutorial_controller.control.control_loop import ControlLoop
from tutorial_controller.control.lifecycle import GoalLifecycle, Outcome
from tutorial_controller.control.log_lines import LogLines
from tutorial_controller.control.server_params import SERVER_PARAMS
from tutorial_controller.control.transport import Transport
from tutorial_controller.ros1.action_status import ActionStatus
from tutorial_controller.ros1.clock_feed import step_waiter
from tutorial_controller.ros1.node import use_realtime
from tutorial_controller.ros1.tuning import TUNING_PARAM

WARN_PERIOD = 5.0   # s between repeated warnings about bad sensor messages (rospy's throttle: ROS time)
SHUTDOWN_LOG_S = 0.5    # wall s the shutdown waits for the goal-end lines still to be written

CONTROL_PARAMS = SERVER_PARAMS + [TUNING_PARAM]


def describe_goal(goal):
    """A goal message as log lines show it: its fields' values."""
    values = ['%.6g' % value if isinstance(value, float) else str(value)
              for value in (getattr(goal, name) for name in goal.__slots__)]
    return values[0] if len(values) == 1 else '(%s)' % ', '.join(values)


def ros_time_s():
    """ROS time now, s: the clock of the rospy servers' controllers and readings."""
    return rospy.get_rostime().to_sec()


class ActionlibTransport(Transport):
    """The lifecycle's actions on actionlib's goal handles, the status heartbeat on ``ActionStatus``."""

    def __init__(self, action_class, send, status, lines):
        spec = action_class()
        self._result_class = type(spec.action_result.result)
        self._feedback_class = type(spec.action_feedback.feedback)
        self.send = send
        self._status = status
        self._lines = lines

    def accept(self, handle):
        handle.set_accepted('goal accepted')

    def feedback(self, handle, payload):
        handle.publish_feedback(self._feedback_class(**payload))

    def end(self, handle, outcome, reason):
        result = self._result_class()
        result.ok = outcome is Outcome.SUCCEEDED
        if outcome is Outcome.SUCCEEDED:
            handle.set_succeeded(result, reason)
        elif outcome is Outcome.ABORTED:
            handle.set_aborted(result, reason)
        else:   # preempted or canceled: an active goal ends PREEMPTED, a pending one RECALLED
            handle.set_canceled(result, reason)

    def log(self, kind, error, text):
        self._lines.line(kind, error, text)

    def time_jumped(self, now_ns):
        now = rospy.Time(*divmod(now_ns, 1000000000))
        self._lines.put(rospy.logwarn, '%s: ROS time moved backwards to %.3f s', rospy.get_name(), now.to_sec())
        self._status.after_jump(now)

    def status_due_ns(self):
        return self._status.due_ns()

    def status_heartbeat(self, now_ns):
        self._status.beat(now_ns)


class ControlServer(object):
    """See the module docstring. ``tuning``: the node's ``ros1.tuning.Tuning``; ``ready_text``: what the
    ready line says of the server."""

    def __init__(self, action_name, action_class, controller, send, settings, tuning, ready_text=''):
        self.action_name = action_name
        self.controller = controller
        self._ready_text = ready_text or '%.0f Hz' % settings['rate']
        self._realtime_priority = settings['realtime_priority']
        period_ns = int(round(1e9 / settings['rate']))
        waiter = step_waiter(period_ns, tuning)
        controller.readings.pace_from(waiter.pace)
        self._server = actionlib.ActionServer(action_name, action_class, self._on_goal, self._on_cancel,
                                              auto_start=False)
        self._status = ActionStatus(self._server, tuning)
        self._lines = LogLines('%s_log' % action_name, self._write_line)
        lifecycle = GoalLifecycle(controller, controller.readings, period_ns, settings['liveness_timeout'],
                                  describe_goal)
        transport = ActionlibTransport(action_class, send, self._status, self._lines)
        self.loop = ControlLoop(lifecycle, waiter, transport, settings['liveness_timeout'])
        self.lock = self.loop.lock
        self._thread = threading.Thread(target=self.loop.run, args=(lambda: not rospy.is_shutdown(),),
                                        name='%s_loop' % action_name, daemon=True)

    def start(self):
        rospy.on_shutdown(self._on_shutdown)
        self._server.start()
        self._status.start()
        if self._realtime_priority:   # every thread so far; the control thread, started next, inherits it
            use_realtime(self._realtime_priority)
        self._lines.start()
        self._thread.start()
        rospy.loginfo('%s: action %s ready (%s)', rospy.get_name(), self.action_name, self._ready_text)

    # --- actionlib's threads: hand over ---------------------------------------------------------------
    def _on_goal(self, handle):
        goal_id = handle.get_goal_id()
        self.loop.goal(goal_id.id, handle, handle.get_goal(), goal_id.stamp.secs * 1000000000 + goal_id.stamp.nsecs)

    def _on_cancel(self, handle):
        self.loop.cancel(handle.get_goal_id().id, handle)

    def _write_line(self, error, text):
        (rospy.logerr if error else rospy.loginfo)('%s: %s', rospy.get_name(), text)

    def _on_shutdown(self):
        self.loop.shut_down()
        self._lines.flush(SHUTDOWN_LOG_S)
