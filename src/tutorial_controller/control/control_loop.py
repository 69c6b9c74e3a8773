"""The control thread of a server, pure: the middleware's callbacks hand events over, one thread runs them
through the goal lifecycle (``control.lifecycle``) and carries out its actions. Both adapters' servers
(``ros1.control_server`` on rospy's actionlib, ``ros2.control_server`` on rclpy's actions) are this loop
with their transport.

``ControlLoop(lifecycle, clock, liveness_timeout)``: ``clock`` is a ``control.step_alarm.StepAlarm``. The
middleware's threads call ``goal(goal_id, handle, goal, stamp_ns)`` and ``cancel(goal_id, handle)``: each
only appends the event and wakes the control thread (``run(running)``, a thread's body). The control
thread wakes when ROS time reaches the next step, when an event comes, and every ``LIVENESS_POLL_S`` wall s
while a goal runs (``IDLE_POLL_S`` without one); every lifecycle call and every action runs in it, under
``lock``, which a law's owner also takes to change the law live.

What a subclass supplies (each called on the control thread, ``lock`` held): ``_send(payload)``,
``_accept(handle)``, ``_feedback(handle, payload)``, ``_end(handle, outcome, reason)``, ``_lines`` (a
``log_lines.LogLines``), ``_time_jumped(now_ns)`` (the actions of a jump back: log it, then
``lifecycle.clock_jumped``); optionally ``_status_due_ns()`` and ``_beat(now_ns)`` (a status heartbeat the
middleware does not send itself), and ``_event_ready(event)`` (False holds an event back to the next
wake-up, ``RETRY_S`` wall s later at most: a middleware whose goal state lags its callback).
"""
import collections
import threading
import time

from tutorial_controller.control.lifecycle import Accept, Command, End, Feedback, Log

LIVENESS_POLL_S = 0.1   # wall s between liveness checks while a goal runs and ROS time stands still
IDLE_POLL_S = 1.0       # wall s between looks at the clock without a goal (a jump back wakes it at once)
RETRY_S = 0.001         # wall s until an event held back is looked at again


class ControlLoop(object):
    def __init__(self, lifecycle, clock, liveness_timeout):
        self._lifecycle = lifecycle
        self._clock = clock
        self._liveness_poll = min(LIVENESS_POLL_S, liveness_timeout / 4.0)
        self._events = collections.deque()   # from the middleware's threads; append and popleft are atomic
        self._held = []                       # events not ready yet (control thread only)
        self.lock = threading.Lock()

    # --- the middleware's threads: hand over, wake ------------------------------------------------------
    def goal(self, goal_id, handle, goal, stamp_ns):
        self._events.append(('goal', goal_id, handle, goal, stamp_ns))
        self._clock.wake()

    def cancel(self, goal_id, handle=None):
        self._events.append(('cancel', goal_id, handle))
        self._clock.wake()

    # --- the control thread ------------------------------------------------------------------------------
    def run(self, running):
        while running():
            with self.lock:
                if self._lifecycle.shutting_down:
                    return
                due, timeout = self._next_wake()
            self._clock.wait(due, timeout)
            with self.lock:
                self._handle_events()

    def _next_wake(self):
        """(ROS ns of the next wake-up or None, wall timeout): a goal's wake-ups are its steps only."""
        lifecycle = self._lifecycle
        if self._events or (lifecycle.active is None and lifecycle.waiting_for_step()):
            return None, 0.0
        timeout = self._liveness_poll if lifecycle.active is not None else IDLE_POLL_S
        if self._held:
            timeout = min(timeout, RETRY_S)
        return lifecycle.wake_up_ns(self._status_due_ns()), timeout

    def _handle_events(self):
        lifecycle, actions = self._lifecycle, []
        jump = self._clock.take_jump()
        if jump is not None:
            actions += self._time_jumped(jump)
        now_ns = self._clock.now_ns()
        events, self._held = self._held, []
        while self._events:
            events.append(self._events.popleft())
        for event in events:
            if not self._event_ready(event):
                self._held.append(event)
            elif event[0] == 'goal':
                _, goal_id, handle, goal, stamp_ns = event
                actions += lifecycle.goal_received(goal_id, handle, goal, stamp_ns, now_ns)
            else:
                actions += lifecycle.cancel_requested(event[1])
        actions += lifecycle.tick(now_ns, time.monotonic())
        self._carry_out(actions)
        self._beat(now_ns)

    def _carry_out(self, actions):
        for action in actions:
            kind = type(action)
            if kind is Command:
                self._send(action.payload)
            elif kind is Feedback:
                self._feedback(action.handle, action.payload)
            elif kind is Accept:
                self._accept(action.handle)
            elif kind is End:
                self._end(action.handle, action.outcome, action.reason)
            elif kind is Log:
                self._lines.line(action.kind, action.error, action.text)

    def shut_down(self, flush_s):
        """At the node's shutdown: the active goal and every waiting one end ABORTED, the safe command goes
        out, the control thread is woken to leave, and the goal-end lines get ``flush_s`` wall s."""
        with self.lock:
            self._carry_out(self._lifecycle.shutdown())
        self._clock.wake()
        self._lines.flush(flush_s)

    # --- hooks -------------------------------------------------------------------------------------------
    def _event_ready(self, event):
        return True

    def _status_due_ns(self):
        return None

    def _beat(self, now_ns):
        pass
