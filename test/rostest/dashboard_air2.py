#!/usr/bin/env python3
"""The AIR-2 page of the dashboard in Debian's chromium against air2.launch, bound to every interface
(reached through loopback only), so that it needs its token: without it (or with a wrong one) the page,
its files and its WebSocket are refused; opened with the token printed in its address, x_dot 0.05 sent
from the page runs in linear mode (the page says so, as the server's feedback does) and the unrolled path
grows; beyond the server's speed limits, or not a number: a message and no goal; STOP cancels the goal."""
import threading
import time
import unittest
from urllib.parse import parse_qs, quote, urlsplit

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

from air2_control_support import Air2ControlProbe
from dashboard_support import GOAL_STATE, Browser, dashboard_url, screenshot, wait_for
from rostest_support import wait_until
from tutorial_controller.msg import MotionControlActionFeedback, MotionControlActionGoal, MotionControlActionResult

# what becomes of a WebSocket opened from the page's origin
SOCKET_OUTCOME = '''(url) => new Promise((resolve) => {
    const socket = new WebSocket(url);
    socket.onopen = () => { socket.close(); resolve('open'); };
    socket.onclose = () => resolve('refused');
})'''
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
        served = urlsplit(dashboard_url('dashboard/url'))   # http://<this host>:<port>/?token=...
        cls.token = parse_qs(served.query).get('token', [''])[0]
        cls.base = 'http://127.0.0.1:%d/' % served.port
        cls.browser = Browser()
        cls.page = cls.browser.page(cls.base + '?token=' + quote(cls.token))

    @classmethod
    def tearDownClass(cls):
        cls.browser.close()

    def send(self, x_dot, y_dot='0', theta_dot='0'):
        self.page.fill('#x_dot', x_dot)
        self.page.fill('#y_dot', y_dot)
        self.page.fill('#theta_dot', theta_dot)
        self.page.click('#send')

    def test_0_without_the_token_page_files_and_socket_are_refused(self):
        self.assertGreaterEqual(len(self.token), 32, 'no generated token in ~url')
        self.assertIn('connected', self.page.get_attribute('#conn', 'class'))   # the page opened with it
        self.browser.context.clear_cookies()   # what the admitted page left: a stranger has none
        stranger = self.browser.context.new_page()
        try:
            # (every near miss of the token is in test/unit/test_dashboard_server.py)
            for query in ('', '?token=' + self.token[:-1]):
                response = stranger.goto(self.base + query)
                self.assertEqual(response.status, 403, query)
                self.assertIn('needs its token', stranger.inner_text('body'), query)
            # a file of the page, asked over HTTP (the browser's cache keeps those the admitted page loaded)
            response = self.browser.context.request.get(self.base + 'static/air2.js')
            self.assertEqual(response.status, 403)
            socket = 'ws://127.0.0.1:%d/ws' % urlsplit(self.base).port
            for query in ('', '?token=wrong-token-here'):
                self.assertEqual(stranger.evaluate(SOCKET_OUTCOME, socket + query), 'refused', query)
            # the same socket with the token opens: what refused the others was the token alone
            self.assertEqual(stranger.evaluate(SOCKET_OUTCOME, socket + '?token=' + quote(self.token)), 'open')
        finally:
            stranger.close()
        self.assertEqual(self.page.get_attribute('#conn', 'class'), 'connected')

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
