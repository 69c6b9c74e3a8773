"""The dashboard on ROS 2 (``ros2.launch tutorial dashboard:=true``, ``air2 dashboard:=true``; node
``ros2.dashboard.node`` on the shared web server ``dashboard.server``) in Debian's chromium driven by
Playwright, as test/rostest/dashboard_servo.py and dashboard_air2.py judge the ROS 1 node: the servo page's
plot receives points, a goal sent from the page goes ACTIVE and the position reaches it (the server's own
/control/error says so), a second goal ends the first (ROS 2's server aborts a preempted goal), kp changed
on the page is what the server's parameter says, text and out-of-limits set-points get a message and no
goal, cancel ends the goal; the WebSocket refuses a page of another origin; AIR-2's page bound wider than
loopback needs its token, sends a cmd_vel goal that runs linear, refuses speeds beyond the limits, and STOP
cancels. The servo screenshot goes to output/images (DASHBOARD_SCREENSHOTS=docs/images renews the docs')."""
import asyncio
import json
import os
import secrets
import socket
import subprocess
import sys
import threading
import time
from urllib.parse import quote

import pytest
import tornado.httpclient
import tornado.websocket
from action_msgs.msg import GoalStatusArray
from geometry_msgs.msg import Vector3
from nav_msgs.msg import Odometry
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import qos_profile_action_status_default

from tutorial_controller.lab.dashboard_bench import HeadlessChromium

LAUNCH = [sys.executable, '-m', 'tutorial_controller.ros2.launch']
CHECKOUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..')
IMAGES = os.path.join(CHECKOUT, os.environ.get('DASHBOARD_SCREENSHOTS', os.path.join('output', 'images')))
PATIENCE_MS = 60000
GOAL_STATE = '''([target, state]) => [...document.querySelectorAll('#goals tr')].some((row) =>
    row.cells[0].textContent === target && row.cells[1].textContent === state)'''
ABORTED, CANCELED, EXECUTING = 6, 5, 2


def free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def wait_until(condition, timeout, what):
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError('timed out after %g s waiting for %s' % (timeout, what))
        time.sleep(0.05)


def socket_opens(port, origin, query=''):
    """'open' (the hello came) or the HTTP status that refused a WebSocket sent with ``origin``."""
    async def attempt():
        request = tornado.httpclient.HTTPRequest('ws://127.0.0.1:%d/ws%s' % (port, query), headers={'Origin': origin})
        try:
            ws = await tornado.websocket.websocket_connect(request)
        except tornado.httpclient.HTTPClientError as error:
            return error.code
        hello = json.loads(await ws.read_message())
        ws.close()
        return 'open' if hello['type'] == 'hello' else hello
    # on a thread of its own: Playwright's sync API holds an event loop on this one
    outcome = []
    thread = threading.Thread(target=lambda: outcome.append(asyncio.run(asyncio.wait_for(attempt(), 30))))
    thread.start()
    thread.join(40)
    return outcome[0]


class Goals(object):
    """The server's goals by its status array: id -> its latest status."""

    def __init__(self, node, action):
        self.lock, self.status = threading.Lock(), {}
        node.create_subscription(GoalStatusArray, action + '/_action/status', self._on_status,
                                 qos_profile_action_status_default)

    def _on_status(self, msg):
        with self.lock:
            for s in msg.status_list:
                self.status[bytes(bytearray(s.goal_info.goal_id.uuid))] = s.status

    def ids(self):
        with self.lock:
            return set(self.status)

    def with_status(self, status):
        with self.lock:
            return {goal for goal, value in self.status.items() if value == status}


class Scenario(object):
    """A ROS 2 launch with the dashboard on ``port``, and a browser."""

    def __init__(self, words, port):
        self.port = port
        self.launch = subprocess.Popen(LAUNCH + words + ['dashboard:=true', 'port:=%d' % port, 'output:=log'])
        self.chromium = HeadlessChromium()
        self.chromium.context.set_default_timeout(PATIENCE_MS)
        self.errors = []

    def page(self, url):
        page = self.chromium.context.new_page()
        page.on('pageerror', lambda error: self.errors.append(str(error)))
        deadline = time.monotonic() + 90
        while True:   # the node listens once the server is up: until then the port is closed
            try:
                response = page.goto(url)
                break
            except Exception:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.5)
        if response.status == 200:
            page.wait_for_selector('#conn.connected')
        return page, response.status

    def close(self):
        self.chromium.close()
        self.launch.send_signal(2)
        try:
            assert self.launch.wait(20) == 0
        except subprocess.TimeoutExpired:
            self.launch.kill()
            raise


def wait_for(page, script, arg=None, timeout_ms=PATIENCE_MS):
    page.wait_for_function(script, arg=arg, timeout=timeout_ms)


@pytest.fixture(scope='module')
def ros(rclpy_context):
    from tutorial_controller.ros2.node import Spinner
    node = rclpy_context.create_node('dashboard_test_%d' % os.getpid())
    spinner = Spinner(node)
    yield node
    spinner.stop(timeout=2.0)
    node.destroy_node()


def test_the_servo_page_on_ros2(ros):
    errors, lock = [], threading.Lock()

    def on_error(msg):
        with lock:
            errors.append((msg.x, msg.y))
    ros.create_subscription(Vector3, '/control/error', on_error, 100)
    goals = Goals(ros, '/pid_control')
    port = free_port()
    scenario = Scenario(['tutorial', 'client:=false', 'real_time_factor:=2'], port)
    try:
        # a page of another site (its Origin) is refused before anything; the dashboard's own is taken
        page, status = scenario.page('http://127.0.0.1:%d/' % port)
        assert status == 200
        assert socket_opens(port, 'http://evil.example') == 403
        assert socket_opens(port, 'http://127.0.0.1:%d' % (port + 1)) == 403
        assert socket_opens(port, 'http://127.0.0.1:%d' % port) == 'open'

        def send(text):
            page.fill('#setpoint', text)
            page.click('#send')
        wait_for(page, "() => document.getElementById('server').textContent === 'up'")
        send('1.0')
        wait_for(page, GOAL_STATE, ['1.000', 'ACTIVE'])
        wait_until(lambda: any(x == 1.0 for x, _ in list(errors)), 60, 'the server running the goal 1.0')
        first = goals.with_status(EXECUTING)
        assert len(first) == 1
        wait_for(page, "() => chart.data[0].length > 20 && Number(document.getElementById('points').textContent) > 20")
        wait_for(page, "() => Math.abs(Number(document.getElementById('position').textContent) - 1.0) < 0.05",
                 timeout_ms=120000)
        with lock:
            setpoint, position = errors[-1]
        assert setpoint == 1.0 and abs(position - 1.0) < 0.1, 'the page says near 1.0, the server %r' % position

        send('-0.5')   # ends the first: ROS 2's server aborts a goal a new one preempts
        wait_for(page, GOAL_STATE, ['-0.500', 'ACTIVE'])
        wait_for(page, GOAL_STATE, ['1.000', 'ABORTED'])
        wait_until(lambda: first <= goals.with_status(ABORTED), 30, 'the first goal aborted')

        wait_for(page, "() => document.getElementById('kp-reported').textContent === '1.5'")
        page.fill('#kp', '2.25')
        page.click('button[data-gain=kp]')
        wait_for(page, "() => document.getElementById('kp-reported').textContent === '2.25'")
        client = AsyncParameterClient(ros, 'TutorialServer')
        assert client.wait_for_services(10.0)
        future = client.get_parameters(['kp'])
        wait_until(future.done, 10, 'the server\'s kp')
        assert future.result().values[0].double_value == 2.25
        wait_for(page, "() => Math.abs(Number(document.getElementById('position').textContent) + 0.5) < 0.1",
                 timeout_ms=120000)
        wait_for(page, "() => document.getElementById('m-rise').textContent !== '-'")
        os.makedirs(IMAGES, exist_ok=True)
        page.screenshot(path=os.path.join(IMAGES, 'dashboard_servo_ros2.png'), full_page=True)

        sent_before = goals.ids()
        for text, says in (('abc', "'abc' is not a number"), ('nan', 'not a finite number'),
                           ('10', 'outside ~position_limits')):
            send(text)
            wait_for(page, "(says) => document.getElementById('message').textContent.includes(says) && "
                           "document.getElementById('message').className === 'error'", says)
        time.sleep(1.1)   # the rate limit's second, and time for a goal that should not have gone
        page.fill('#kp', '1000')
        page.click('button[data-gain=kp]')
        wait_for(page, "() => document.getElementById('message').textContent.includes('outside the server')")
        assert goals.ids() == sent_before, 'a bad set-point reached the server'

        active = goals.with_status(EXECUTING)
        page.click('#cancel')
        wait_for(page, GOAL_STATE, ['-0.500', 'PREEMPTED'])
        wait_until(lambda: active and active <= goals.with_status(CANCELED), 30, 'the goal canceled')
        assert scenario.errors == [], 'JavaScript errors on the page'
    finally:
        scenario.close()


def test_the_air2_page_on_ros2_bound_wider_needs_its_token(ros):
    odometry = []
    ros.create_subscription(Odometry, '/air2/ground_truth/odom', lambda msg: odometry.append(msg), 10)
    goals = Goals(ros, '/air2/air2_control')
    port, token = free_port(), secrets.token_urlsafe(16)
    scenario = Scenario(['air2', 'client:=false', 'real_time_factor:=4', 'bind:=0.0.0.0', 'token:=' + token], port)
    try:
        stranger, status = scenario.page('http://127.0.0.1:%d/' % port)
        assert status == 403 and 'needs its token' in stranger.inner_text('body')
        stranger.close()
        assert socket_opens(port, 'http://127.0.0.1:%d' % port) == 403
        assert socket_opens(port, 'http://evil.example', '?token=' + quote(token)) == 403
        page, status = scenario.page('http://127.0.0.1:%d/?token=%s' % (port, quote(token)))
        assert status == 200

        def send(x_dot, y_dot='0', theta_dot='0'):
            page.fill('#x_dot', x_dot)
            page.fill('#y_dot', y_dot)
            page.fill('#theta_dot', theta_dot)
            page.click('#send')
        wait_for(page, "() => document.getElementById('server').textContent === 'up'")
        wait_until(lambda: odometry, 90, 'the simulator')
        for args, says in ((('0.5',), 'exceeds max_linear_speed'), (('fast',), "'fast' is not a number")):
            send(*args)
            wait_for(page, "(says) => document.getElementById('message').textContent.includes(says) && "
                           "document.getElementById('message').className === 'error'", says)
        assert goals.ids() == set()
        time.sleep(1.1)   # the rate limit's second
        send('0.05')
        wait_for(page, GOAL_STATE, ['0.050, 0.000, 0.000', 'ACTIVE'])
        wait_for(page, "() => document.getElementById('mode').textContent === 'linear'")
        wait_for(page, "() => charts[0].data[0].length > 20")
        running = goals.with_status(EXECUTING)
        assert len(running) == 1
        page.click('#stop')
        wait_for(page, GOAL_STATE, ['0.050, 0.000, 0.000', 'PREEMPTED'])
        wait_until(lambda: running <= goals.with_status(CANCELED), 30, 'the goal canceled')
        assert scenario.errors == [], 'JavaScript errors on the page'
    finally:
        scenario.close()
