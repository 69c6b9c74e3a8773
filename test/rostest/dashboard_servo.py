#!/usr/bin/env python3
"""The servo page of the dashboard in Debian's chromium against tutorial.launch, on loopback (no token
needed): the plot receives points; a goal sent from the page goes ACTIVE and the position reaches it; a
second goal preempts the first; kp changed on the page is what the server reports (and ``dynparam get``
says); text, NaN, out-of-limits and a flood of clicks get a message and send nothing the server would
reject; two tabs at once; a simulator restart shows the abort reason and the page keeps working; a
dashboard that goes away shows as disconnected; its WebSocket refuses a page of another origin. Every check is judged by what the server published (its
goal, result and /control/error topics), the page by conditions waited for with generous timeouts."""
import subprocess
import threading
import time
import unittest
from urllib.parse import urlsplit

import rosnode
import rospy
import rostest
import yaml
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Vector3

from dashboard_support import GOAL_STATE, Browser, dashboard_url, screenshot, socket_outcome, wait_for
from rostest_support import wait_until
from servo_test_support import LogWatch, ServoProbe
from tutorial_controller.msg import TutorialActionGoal, TutorialActionResult


class ServerEvents(object):
    """What the server's topics say: goals sent to it, their results, the latest /control/error."""

    def __init__(self):
        self.lock = threading.Lock()
        self.goals, self.results, self.error = [], [], None
        rospy.Subscriber('/pid_control/goal', TutorialActionGoal, self._on_goal, queue_size=100)
        rospy.Subscriber('/pid_control/result', TutorialActionResult, self._on_result, queue_size=100)
        rospy.Subscriber('/control/error', Vector3, self._on_error, queue_size=10)

    def _on_goal(self, msg):
        with self.lock:
            self.goals.append((msg.goal_id.id, msg.goal.position))

    def _on_result(self, msg):
        with self.lock:
            self.results.append((msg.status.goal_id.id, msg.status.status, msg.status.text))

    def _on_error(self, msg):
        with self.lock:
            self.error = (msg.x, msg.y)

    def goal_ids(self, position):
        with self.lock:
            return [goal_id for goal_id, p in self.goals if p == position]

    def result(self, goal_id):
        with self.lock:
            return next(((status, text) for i, status, text in self.results if i == goal_id), None)


def dynparam_get(node):
    out = subprocess.check_output(['rosrun', 'dynamic_reconfigure', 'dynparam', 'get', node], timeout=60)
    return yaml.safe_load(out)


class ServoPage(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.events = ServerEvents()
        cls.log = LogWatch()
        cls.url = dashboard_url()
        cls.browser = Browser()
        cls.page = cls.browser.page(cls.url)

    @classmethod
    def tearDownClass(cls):
        cls.browser.close()

    def send(self, text):
        self.page.fill('#setpoint', text)
        self.page.click('#send')

    def test_0_the_socket_refuses_a_page_of_another_origin(self):
        port = urlsplit(self.url).port
        socket = 'ws://127.0.0.1:%d/ws' % port
        self.assertEqual(socket_outcome(socket, 'http://evil.example'), 403)
        self.assertEqual(socket_outcome(socket, 'http://127.0.0.1:%d' % (port + 1)), 403)
        self.assertEqual(socket_outcome(socket, 'http://127.0.0.1:%d' % port), 'open')

    def test_1_goal_active_plot_points_position_reached(self):
        self.assertNotIn('token', self.url, 'on loopback the page needs no token')
        page = self.page
        wait_for(page, "() => document.getElementById('server').textContent === 'up'")
        # the server takes a goal only once it reads the encoder: until then it aborts "no reading yet"
        self.assertTrue(ServoProbe().wait_for_encoder(60), 'the server never heard the encoder')
        self.send('1.0')
        self.assertTrue(wait_until(lambda: self.events.goal_ids(1.0), 60), 'the server never got the goal 1.0')
        wait_for(page, GOAL_STATE, ['1.000', 'ACTIVE', ''])
        wait_for(page, "() => chart.data[0].length > 20 && Number(document.getElementById('points').textContent) > 20")
        wait_for(page, "() => Math.abs(Number(document.getElementById('position').textContent) - 1.0) < 0.05",
                 timeout_ms=120000)
        with self.events.lock:
            setpoint, position = self.events.error
        self.assertEqual(setpoint, 1.0)
        self.assertLess(abs(position - 1.0), 0.1, 'the page says near 1.0, the server says %r' % position)

    def test_2_second_goal_preempts_the_first(self):
        first = self.events.goal_ids(1.0)[-1]
        self.send('-0.5')
        self.assertTrue(wait_until(lambda: self.events.result(first) is not None, 60))
        status, text = self.events.result(first)
        self.assertEqual(status, GoalStatus.PREEMPTED, text)
        wait_for(self.page, GOAL_STATE, ['1.000', 'PREEMPTED', 'preempted by a new goal'])
        wait_for(self.page, GOAL_STATE, ['-0.500', 'ACTIVE', ''])

    def test_3_kp_change_is_what_the_server_reports(self):
        page = self.page
        wait_for(page, "() => document.getElementById('kp-reported').textContent === '1.5'")
        page.fill('#kp', '2.25')
        page.click('button[data-gain=kp]')
        wait_for(page, "() => document.getElementById('kp-reported').textContent === '2.25'")
        self.assertEqual(dynparam_get('/TutorialServer')['kp'], 2.25)
        # the position comes to -0.5 with the new gain; the screenshot shows both steps (the last few
        # hundredths can take a while: the integral creeps over the simulated servo's friction)
        wait_for(page, "() => Math.abs(Number(document.getElementById('position').textContent) + 0.5) < 0.1",
                 timeout_ms=120000)
        wait_for(page, "() => document.getElementById('m-rise').textContent !== '-'")
        screenshot(page, 'dashboard_servo.png')

    def test_4_bad_input_gets_a_message_and_sends_nothing(self):
        page = self.page
        with self.events.lock:
            sent_before = len(self.events.goals)
        for text, says in (('abc', "'abc' is not a number"), ('nan', 'not a finite number'), ('', 'empty'),
                           ('10', 'outside ~position_limits')):
            self.send(text)
            wait_for(page, "(says) => document.getElementById('message').textContent.includes(says) && "
                           "document.getElementById('message').className === 'error'", says)
        # the page's limiter counts every request, refused ones too: at most 5 a second (validation.RateLimit);
        # a fast machine (or a loaded one that bunches the clicks) sends the four above and the two below
        # within one second, and the sixth then says 'at most 5 a second' instead
        time.sleep(1.1)
        page.fill('#kp', 'abc')
        page.click('button[data-gain=kp]')
        wait_for(page, "() => document.getElementById('message').textContent.includes(\"kp: 'abc' is not a number\")")
        page.fill('#kp', '1000')
        page.click('button[data-gain=kp]')
        wait_for(page, "() => document.getElementById('message').textContent.includes('outside the server')")
        time.sleep(1.0)
        with self.events.lock:
            self.assertEqual(len(self.events.goals), sent_before, 'a bad set-point reached the server')
        self.assertEqual(dynparam_get('/TutorialServer')['kp'], 2.25)

        # a flood of clicks: a few goals go, the rest get a message
        page.fill('#setpoint', '-0.5')
        page.evaluate("() => { for (let i = 0; i < 30; i++) document.getElementById('send').click(); }")
        wait_for(page, "() => document.getElementById('message').textContent.includes('at most 5 a second')")
        time.sleep(1.0)
        with self.events.lock:
            flood = len(self.events.goals) - sent_before
        self.assertGreaterEqual(flood, 1)
        self.assertLessEqual(flood, 10, '%d goals from 30 clicks' % flood)

    def test_5_two_tabs(self):
        second = self.browser.page(self.url)
        try:
            wait_for(second, GOAL_STATE, ['-0.500', 'ACTIVE', ''])
            wait_for(second, "() => chart.data[0].length > 20")
            wait_for(self.page, "() => document.getElementById('conn').className === 'connected'")
        finally:
            second.close()

    def test_6_simulator_restart_shows_the_abort_reason(self):
        page = self.page
        active = self.events.goal_ids(-0.5)[-1]
        self.assertTrue(self.log.wait_connected('/TutorialServer'))
        rosnode.kill_nodes(['/servo_sim'])   # tutorial.launch sim_respawn:=true starts it again, its clock from 0
        self.assertTrue(wait_until(lambda: self.events.result(active) is not None, 90))
        status, text = self.events.result(active)
        self.assertEqual(status, GoalStatus.ABORTED, text)
        # the server's reason: the jump back, or, when the respawn takes longer than ~liveness_timeout
        # (2 wall s), ROS time or the encoder making no progress; the page shows what it gave
        self.assertTrue('ROS time jumped back' in text or '~liveness_timeout' in text, text)
        wait_for(page, GOAL_STATE, ['-0.500', 'ABORTED', text], timeout_ms=90000)
        # the page goes on with the new simulation, once the server has it: its clock's jump handled (a
        # respawn can take longer than the liveness abort: a goal before it is rightly aborted) and its
        # readings heard
        self.assertTrue(self.log.wait_said('/TutorialServer', 'ROS time moved backwards', 90),
                        'the server never saw the new simulation')
        self.assertTrue(ServoProbe().wait_for_encoder(60), 'the server never heard the new encoder')
        self.send('0.3')
        self.assertTrue(wait_until(lambda: self.events.goal_ids(0.3), 60))
        wait_for(page, GOAL_STATE, ['0.300', 'ACTIVE', ''])
        wait_for(page, "() => Math.abs(Number(document.getElementById('position').textContent) - 0.3) < 0.1",
                 timeout_ms=120000)

    def test_7_dashboard_gone_shows_disconnected(self):
        page = self.page
        rosnode.kill_nodes(['/dashboard'])
        wait_for(page, "() => document.getElementById('conn').className === 'disconnected'")
        with self.events.lock:
            sent_before = len(self.events.goals)
        self.send('0.2')
        wait_for(page, "() => document.getElementById('message').textContent.includes('nothing sent')")
        with self.events.lock:
            self.assertEqual(len(self.events.goals), sent_before)
        self.assertEqual(self.browser.errors, [], 'JavaScript errors on the page')


if __name__ == '__main__':
    rospy.init_node('dashboard_servo_test')
    rostest.rosrun('tutorial_controller', 'dashboard_servo', ServoPage)
