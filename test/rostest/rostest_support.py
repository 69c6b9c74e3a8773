"""What all the rostests share: waiting on a condition with the test's own (wall-clock) patience, the names
of the goal states, and the goal side of a probe that drives a server through a real action client."""
import threading
import time

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus

STATE_NAMES = {value: name for name, value in vars(GoalStatus).items() if name.isupper()}
TERMINAL = (GoalStatus.PREEMPTED, GoalStatus.SUCCEEDED, GoalStatus.ABORTED, GoalStatus.REJECTED,
            GoalStatus.RECALLED, GoalStatus.LOST)


def wait_until(predicate, timeout, poll=0.005):
    """True once predicate() holds, False after timeout wall seconds."""
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline or rospy.is_shutdown():
            return bool(predicate())
        time.sleep(poll)
    return True


class ActionProbe(object):
    """Sends goals through ``actionlib.ActionClient(action_name, action_class)``, keeps their handles and
    waits on their states; ``lock`` guards what a subclass records from its callbacks."""

    def __init__(self, action_name, action_class):
        self.lock = threading.Lock()
        self.client = actionlib.ActionClient(action_name, action_class)
        self._handles = []

    def _send_goal(self, goal, **callbacks):
        handle = self.client.send_goal(goal, **callbacks)
        self._handles.append(handle)
        return handle

    @staticmethod
    def status(handle):
        try:
            return handle.get_goal_status()
        except Exception:
            return None

    def wait_active(self, handle, timeout=10.0):
        return wait_until(lambda: self.status(handle) == GoalStatus.ACTIVE, timeout)

    def wait_terminal(self, handle, timeout=10.0):
        """(status, status text, result.ok or None) once the goal is done or after ``timeout`` wall s."""
        wait_until(lambda: handle.get_comm_state() == actionlib.CommState.DONE, timeout)
        result = handle.get_result()
        return self.status(handle), handle.get_goal_status_text(), None if result is None else result.ok

    def cancel_all(self):
        for handle in self._handles:
            if handle.get_comm_state() != actionlib.CommState.DONE:
                handle.cancel()
