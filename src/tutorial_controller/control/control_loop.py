"""The control thread of a server, pure: the middleware's callbacks hand events over, one thread runs them
through the goal lifecycle (``control.lifecycle``) and hands its actions to the middleware's transport
(``control.transport.Transport``). Both adapters (``ros1.control_server`` on rospy's actionlib,
``ros2.control_server`` on rclpy's actions) build this loop with their transport; neither subclasses it.

``ControlLoop(lifecycle, waiter, transport, liveness_timeout)``: ``waiter`` is a
``control.step_waiter.StepWaiter``. The middleware's threads call ``goal(goal_id, handle, goal, stamp_ns)``
and ``cancel(goal_id, handle)``: each only appends the event and wakes the control thread (``run(running)``,
a thread's body). The control thread wakes when ROS time reaches the next step, when an event comes, and
every ``LIVENESS_POLL_S`` wall s while a goal runs (``IDLE_POLL_S`` without one); every lifecycle call and
every transport call runs in it, under ``lock``, which a law's owner also takes to change the law live.
"""
import collections
import threading
import time

from tutorial_controller.control.lifecycle import Accept, Command, End, Feedback, Log

LIVENESS_POLL_S = 0.1   # wall s between liveness checks while a goal runs and ROS time stands still
IDLE_POLL_S = 1.0       # wall s between looks at the clock without a goal (a jump back wakes it at once)
RETRY_S = 0.001         # wall s until an event held back is looked at again


class ControlLoop(object):
    def __init__(self, lifecycle, waiter, transport, liveness_timeout):
        self.lifecycle = lifecycle
        self._waiter = waiter
        self._transport = transport
        self._liveness_poll = min(LIVENESS_POLL_S, liveness_timeout / 4.0)
        self._events = collections.deque()   # from the middleware's threads; append and popleft are atomic
        self._not_ready = []                  # events the transport held back (control thread only)
        self.lock = threading.Lock()

    # --- the middleware's threads: hand over, wake ------------------------------------------------------
    def goal(self, goal_id, handle, goal, stamp_ns):
        self._events.append(('goal', goal_id, handle, goal, stamp_ns))
        self._waiter.wake()

    def cancel(self, goal_id, handle=None):
        self._events.append(('cancel', goal_id, handle))
        self._waiter.wake()

    # --- the control thread ------------------------------------------------------------------------------
    def run(self, running):
        while running():
            with self.lock:
                if self.lifecycle.shutting_down:
                    return
                due, timeout = self._next_wake()
            self._waiter.wait(due, timeout)
            with self.lock:
                self._handle_events()

    def _next_wake(self):
        """(ROS ns of the next wake-up or None, wall timeout): a goal's wake-ups are its steps only."""
        lifecycle = self.lifecycle
        if self._events or (lifecycle.active is None and lifecycle.waiting_for_step()):
            return None, 0.0
        timeout = self._liveness_poll if lifecycle.active is not None else IDLE_POLL_S
        if self._not_ready:
            timeout = min(timeout, RETRY_S)
        return lifecycle.wake_up_ns(self._transport.status_due_ns()), timeout

    def _handle_events(self):
        lifecycle, transport, actions = self.lifecycle, self._transport, []
        jump = self._waiter.take_jump()
        if jump is not None:
            transport.time_jumped(jump)
            actions += lifecycle.clock_jumped(jump)
        now_ns = self._waiter.now_ns()
        transport.take_readings()
        events, self._not_ready = self._not_ready, []
        while self._events:
            events.append(self._events.popleft())
        for event in events:
            if not transport.ready(event):
                self._not_ready.append(event)
            elif event[0] == 'goal':
                _, goal_id, handle, goal, stamp_ns = event
                actions += lifecycle.goal_received(goal_id, handle, goal, stamp_ns, now_ns)
            else:
                actions += lifecycle.cancel_requested(event[1])
        actions += lifecycle.tick(now_ns, time.monotonic())
        self._carry_out(actions)
        transport.status_heartbeat(now_ns)

    def _carry_out(self, actions):
        transport = self._transport
        for action in actions:
            kind = type(action)
            if kind is Command:
                transport.send(action.payload)
            elif kind is Feedback:
                transport.feedback(action.handle, action.payload)
            elif kind is Accept:
                transport.accept(action.handle)
            elif kind is End:
                transport.end(action.handle, action.outcome, action.reason)
            elif kind is Log:
                transport.log(action.kind, action.error, action.text)

    def shut_down(self):
        """At the node's shutdown: the active goal and every waiting one end ABORTED, the safe command goes
        out, and the control thread is woken to leave."""
        with self.lock:
            self._carry_out(self.lifecycle.shutdown())
        self._waiter.wake()
