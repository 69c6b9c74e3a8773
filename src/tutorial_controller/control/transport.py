"""What a middleware hands the control loop (``control.control_loop.ControlLoop``), pure: how the lifecycle's
actions reach it. The loop calls every method on its control thread, with its lock held.

Required:
``send(command)``
    Publish a command the controller returned (the safe one included).
``accept(handle)``
    The goal becomes the active one (actionlib: ACCEPTED; ROS 2: EXECUTING).
``feedback(handle, payload)``
    Publish the feedback (a dict of the feedback's fields).
``end(handle, outcome, reason)``
    The goal's terminal state (``lifecycle.Outcome``) with its reason.
``log(kind, error, text)``
    A log line, written off the control thread (``log_lines.LogLines.line``).
``time_jumped(now_ns)``
    ROS time went back to ``now_ns``: say so; the loop then hands the jump to the lifecycle.

Optional (the defaults here):
``ready(event)``
    False holds a goal or cancel event back to the next wake-up (a middleware whose goal state lags its
    callback); an event is ``('goal', goal_id, handle, goal, stamp_ns)`` or ``('cancel', goal_id, handle)``.
``take_readings()``
    The sensors' messages the middleware left for the control thread to take, taken (into the controller's
    readings) before the events and the step of each wake-up.
``status_due_ns()`` and ``status_heartbeat(now_ns)``
    A status message the middleware does not send by itself: when it is due (ROS ns, or None) and the
    chance to send it, at every wake-up.
"""


class Transport(object):
    def send(self, command):
        raise NotImplementedError

    def accept(self, handle):
        raise NotImplementedError

    def feedback(self, handle, payload):
        raise NotImplementedError

    def end(self, handle, outcome, reason):
        raise NotImplementedError

    def log(self, kind, error, text):
        raise NotImplementedError

    def time_jumped(self, now_ns):
        raise NotImplementedError

    def ready(self, event):
        return True

    def take_readings(self):
        pass

    def status_due_ns(self):
        return None

    def status_heartbeat(self, now_ns):
        pass
