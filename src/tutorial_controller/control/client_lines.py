"""The chapter's client lines (its doneCb / activeCb / feedbackCb), pure: what a topic-to-goal client says,
whatever its middleware (``ros1.goal_client`` on rospy, ``ros2.goal_client`` on rclpy).

``ClientLines(writer, info, error, feedback_period, clock)`` hands each line to ``writer``
(``log_lines.LineWriter``: a thread of its own writes them, so that a terminal that stops reading holds no
middleware thread), ``info(text)`` / ``error(text)`` being the middleware's loggers; feedback lines at most
one per ``feedback_period`` s of ``clock``. ``CLIENT_PARAMS``: the clients' one param.
"""
from tutorial_controller.control.log_lines import LogBudget
from tutorial_controller.params import Param, non_negative

CLIENT_PARAMS = [Param('feedback_log_period', 1.0, float, non_negative)]
SHUTDOWN_LOG_S = 0.5    # wall s a client's shutdown waits for the lines still to be written


class ClientLines(object):
    def __init__(self, writer, info, error, feedback_period, clock):
        self._writer, self._info, self._error = writer, info, error
        self._feedback_budget = LogBudget(feedback_period, clock=clock)

    def refused(self, name, problem):
        self._writer.put(self._error, '%s: %s: no goal sent' % (name, problem))

    def done(self, state_name, text, ok):
        self._writer.put(self._info, 'Finished in state [%s]: %s' % (state_name, text))
        self._writer.put(self._info, 'Result: %i' % ok)

    def active(self):
        self._writer.put(self._info, 'Goal just went active...')

    def feedback(self, text):
        """``text``: a function giving the line, called only when it goes out."""
        if self._feedback_budget.take('feedback')[0]:
            self._writer.put(self._info, text())
