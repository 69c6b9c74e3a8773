"""The chapter's ControllerClient, generalised: each message on a topic becomes a goal of an action.

Subclasses say how a message becomes a goal (``goal_from``) and how feedback reads (``feedback_text``);
this class waits for the server, sends each goal (which preempts the one before) and logs as the chapter's
doneCb / activeCb / feedbackCb do, feedback throttled (``~feedback_log_period`` s of ROS time). A message
that cannot become a goal is logged as an error and nothing is sent.

The lines (``control.client_lines``, shared with the rclpy clients) are written by a thread of their own
(``control.log_lines.LineWriter``): actionlib calls the
callbacks in the threads that read the server's status, feedback and result, and /cmd_pos's thread sends
the goals. A terminal that stops reading (Ctrl-S) holds only the writer; actionlib's threads, held in a
line, missed the transitions of every goal sent meanwhile and then replayed stale ones as errors.

:ROS Parameters:
    ``~feedback_log_period`` (float, 1.0): s between feedback log lines.
"""
import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus

from tutorial_controller.control.client_lines import CLIENT_PARAMS, SHUTDOWN_LOG_S, ClientLines
from tutorial_controller.control.log_lines import LineWriter
from tutorial_controller.ros1.node import read_private


STATE_NAMES = {value: name for name, value in vars(GoalStatus).items() if name.isupper()}


class TopicGoalClient(object):
    def __init__(self, action_name, action_class, topic, msg_class, queue_size=100):
        self._settings = read_private(CLIENT_PARAMS)
        self._name = rospy.get_name()
        writer = LineWriter('%s log' % self._name)
        writer.start()
        rospy.on_shutdown(lambda: writer.flush(SHUTDOWN_LOG_S))
        self._lines = ClientLines(writer, rospy.loginfo, rospy.logerr, self._settings['feedback_log_period'],
                                  clock=lambda: rospy.get_rostime().to_sec())
        self._client = actionlib.SimpleActionClient(action_name, action_class)
        rospy.loginfo('%s Waiting For Server...', self._name)
        while not self._client.wait_for_server(rospy.Duration(5.0)):
            if rospy.is_shutdown():
                return
            rospy.loginfo('%s still waiting for action server %s', self._name, rospy.resolve_name(action_name))
        rospy.loginfo('%s Got a Server...', self._name)
        self._sub = rospy.Subscriber(topic, msg_class, self._on_message, queue_size=queue_size, tcp_nodelay=True)

    def goal_from(self, msg):
        """(goal, None), or (None, why the message cannot become a goal)."""
        raise NotImplementedError

    def feedback_text(self, feedback):
        raise NotImplementedError

    def _on_message(self, msg):
        goal, problem = self.goal_from(msg)
        if problem:   # this thread sends the next goal: it does not wait on the terminal either
            self._lines.refused(self._name, problem)
            return
        self._client.send_goal(goal, done_cb=self._on_done, active_cb=self._on_active,
                               feedback_cb=self._on_feedback)

    # --- actionlib's threads: the lines go to the writer ----------------------------------------------
    def _on_done(self, state, result):
        self._lines.done(STATE_NAMES.get(state, state), self._client.get_goal_status_text(),
                         result.ok if result is not None else 0)

    def _on_active(self):
        self._lines.active()

    def _on_feedback(self, feedback):
        self._lines.feedback(lambda: self.feedback_text(feedback))
