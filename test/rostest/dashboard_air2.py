#!/usr/bin/env python3
"""The AIR-2 page of the dashboard in Debian's chromium against air2.launch (issue 12): x_dot 0.05 sent
from the page runs in linear mode (the page says so, as the server's feedback does) and the unrolled path
grows; beyond the server's speed limits, or not a number: a message and no goal; STOP cancels the goal."""
import threading
import time
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from air2_control_support import Air2ControlProbe
from dashboard_support import GOAL_STATE, Browser, dashboard_url, screenshot, wait_for
from rostest_support import wait_until
from tutorial_controller.msg import MotionControlActionFeedback, MotionControlActionGoal, MotionControlActionResult

PATH_EXTENT = '''() => path.length > 1 ? Math.hypot(path[path.length - 1][0] - path[0][0],
                                                    path[path.length - 1][1] - path[0][1]) : 0'''


class ServerEvents(object):
    def __init__(self):
        self.lock = threading.Lock()
        self.goals, self.results, self.modes = [], [], []
        rospy.Subscriber('air2_control/goal', MotionControlActionGoal, self._on_goal, queue_size=100)
        rospy.Subscriber('air2_control/result', MotionControlActionResult, self._on_result, queue_size=100)
        rospy.Subscriber('air2_control/feedback', MotionControlActionFeedback, self._on_feedback, queue_size=100)

    def _on_goal(self, msg):
        with self.lock:
            self.goals.append((msg.goal_id.id, (msg.goal.x_dot, msg.goal.y_dot, msg.goal.theta_dot)))

    def _on_result(self, msg):
        with self.lock:
            self.results.append((msg.status.goal_id.id, msg.status.status, msg.status.text))

    def _on_feedback(self, msg):
        with self.lock:
            self.modes.append((msg.status.goal_id.id, msg.feedback.mode))

    def result(self, goal_id):
        with self.lock:
            return next(((status, text) for i, status, text in self.results if i == goal_id), None)


class Air2Page(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.events = ServerEvents()
        cls.url = dashboard_url('dashboard/url')
        cls.browser = Browser()
        cls.page = cls.browser.page(cls.url)

    @classmethod
    def tearDownClass(cls):
        cls.browser.close()

    def send(self, x_dot, y_dot='0', theta_dot='0'):
        self.page.fill('#x_dot', x_dot)
        self.page.fill('#y_dot', y_dot)
        self.page.fill('#theta_dot', theta_dot)
        self.page.click('#send')

    def test_1_x_dot_runs_linear_and_the_path_grows(self):
        page = self.page
        self.assertTrue(Air2ControlProbe().wait_ready(90), 'the server or its sensors never came up')
        wait_for(page, "() => document.getElementById('server').textContent === 'up'")
        self.send('0.05')
        self.assertTrue(wait_until(lambda: self.events.goals, 60), 'the server never got the goal')
        goal_id, goal = self.events.goals[-1]
        self.assertEqual(goal, (0.05, 0.0, 0.0))
        wait_for(page, GOAL_STATE, ['0.050, 0.000, 0.000', 'ACTIVE', ''])
        wait_for(page, "() => document.getElementById('mode').textContent === 'linear'")
        with self.events.lock:
            self.assertIn((goal_id, 'linear'), self.events.modes)
        wait_for(page, "() => document.getElementById('phase').textContent === 'driving'", timeout_ms=120000)
        extent = page.evaluate(PATH_EXTENT)
        wait_for(page, "(before) => (%s)() > before + 0.1" % PATH_EXTENT, extent, timeout_ms=180000)
        self.assertGreater(page.evaluate("() => charts[0].data[0].length"), 20, 'no velocity samples drawn')
        screenshot(page, 'dashboard_air2.png')

    def test_2_beyond_the_limits_or_not_a_number_sends_nothing(self):
        page = self.page
        with self.events.lock:
            sent_before = len(self.events.goals)
        for args, says in ((('0.5',), 'exceeds max_linear_speed'), (('0', '0', '1.0'), 'exceeds max_angular_speed'),
                           (('0.08', '0.08'), 'exceeds max_linear_speed'), (('fast',), "'fast' is not a number"),
                           (('inf',), 'not a finite number')):
            self.send(*args)
            wait_for(page, "(says) => document.getElementById('message').textContent.includes(says) && "
                           "document.getElementById('message').className === 'error'", says)
        time.sleep(1.0)
        with self.events.lock:
            self.assertEqual(len(self.events.goals), sent_before, 'a goal the server would reject was sent')

    def test_3_stop_cancels_the_goal(self):
        page = self.page
        goal_id = self.events.goals[-1][0]
        self.assertIsNone(self.events.result(goal_id), 'the x_dot goal ended before STOP')
        page.click('#stop')
        self.assertTrue(wait_until(lambda: self.events.result(goal_id) is not None, 60))
        status, text = self.events.result(goal_id)
        self.assertEqual(status, GoalStatus.PREEMPTED, text)
        wait_for(page, GOAL_STATE, ['0.050, 0.000, 0.000', 'PREEMPTED', text])
        self.assertEqual(self.browser.errors, [], 'JavaScript errors on the page')


if __name__ == '__main__':
    rospy.init_node('dashboard_air2_test')
    rostest.rosrun('tutorial_controller', 'dashboard_air2', Air2Page)
