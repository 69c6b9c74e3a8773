"""The dashboard's web server (tornado on 127.0.0.1, no master): the token refuses the page, its files and
its WebSocket, and admits them with it (as argument, or as the cookie the admitted page sets); a page gets
its side's opening messages and frames; requests are the side's table, rate-limited where it says so, a
blocking one off the loop; the WebSocket refuses a page of another origin. The server is the one both
flavours' nodes run (``dashboard.server``). The side is a real ``side.RobotPage`` on the pure models, its handlers recording."""
import ast
import asyncio
import json
import os
import threading

import pytest
import tornado.httpclient
import tornado.websocket

from tutorial_controller.dashboard import server as web_server
from tutorial_controller.dashboard.access import same_origin
from tutorial_controller.dashboard.access import Access
from tutorial_controller.dashboard.frames import FrameBuffer
from tutorial_controller.dashboard.model import GoalLog
from tutorial_controller.dashboard.panels import Goals
from tutorial_controller.dashboard.robot_page import Request, RobotPage
from tutorial_controller.dashboard.validation import RateLimit, number

TOKEN = 'the-right-token'


class Held(object):
    def __init__(self):
        self.calls = []

    def start(self):
        self.calls.append('start')

    def stop(self):
        self.calls.append('stop')


class RecordingSide(RobotPage):
    """A servo-like page whose requests are recorded instead of reaching a robot."""
    page = 'servo.html'

    def __init__(self):
        self.sent = []
        self.loop_thread = threading.current_thread()
        requests = {'goal': Request(self.goal, limit='goal'), 'cancel': Request(self.cancel),
                    'gain': Request(self.gain, limit='gain change', blocking=True)}
        super(RecordingSide, self).__init__({'page': 'servo', 'limits': [-1.0, 1.0]}, FrameBuffer(('position',)),
                                            [Goals(GoalLog(), threading.Event(), lambda: True)], requests, Held())

    def goal(self, request):
        position = number(request.get('setpoint'), 'set-point')
        self.sent.append(('goal', position))
        return 'goal %g sent' % position

    def cancel(self, _request):
        self.sent.append(('cancel',))
        return 'cancel sent'

    def gain(self, request):
        self.sent.append(('gain', threading.current_thread() is self.loop_thread))
        if request.get('value') == 'boom':
            raise RuntimeError('the service went away')
        return 'kp set'


class Server(object):
    """A dashboard of a ``RecordingSide`` on 127.0.0.1, any free port, with ``access``."""

    def __init__(self, access):
        self.side = RecordingSide()
        self.dashboard = web_server.Dashboard(self.side, access, '127.0.0.1', 0)
        self.port = self.dashboard.listen()
        self.http = tornado.httpclient.AsyncHTTPClient()

    def url(self, path, scheme='http'):
        return '%s://127.0.0.1:%d%s' % (scheme, self.port, path)

    async def get(self, path, **headers):
        return await self.http.fetch(self.url(path), raise_error=False, headers=headers)

    async def connect(self, path='/ws', **headers):
        request = tornado.httpclient.HTTPRequest(self.url(path, 'ws'), headers=headers)
        return await tornado.websocket.websocket_connect(request)

    async def open_page(self):
        """A WebSocket past its opening messages (the goals come last)."""
        socket = await self.connect()
        await self.messages_until(socket, 'goals')
        return socket

    async def refused_socket(self, path='/ws', **headers):
        with pytest.raises(tornado.httpclient.HTTPClientError) as refused:
            await self.connect(path, **headers)
        return refused.value.code

    @staticmethod
    async def messages_until(socket, kind):
        seen = []
        while not seen or seen[-1]['type'] != kind:
            text = await socket.read_message()
            assert text is not None, 'closed after %s' % [m['type'] for m in seen]
            seen.append(json.loads(text))
        return seen

    async def ask(self, socket, request):
        socket.write_message(json.dumps(request))
        return (await self.messages_until(socket, 'reply'))[-1]


def serve(access, test, timeout=30.0):
    """Runs ``test(server)`` on a fresh event loop against a new dashboard."""
    async def run():
        server = Server(access)
        try:
            await asyncio.wait_for(test(server), timeout)
        finally:
            server.dashboard.http_server.stop()
    asyncio.run(run())


LOOPBACK = Access('127.0.0.1')
WIDER = Access('0.0.0.0', TOKEN)   # as bound to 0.0.0.0: the rule is the access's; the server listens on loopback


def test_on_loopback_page_files_and_socket_need_no_token():
    async def test(server):
        page = await server.get('/')
        assert page.code == 200 and b'/static/servo.js' in page.body and 'Set-Cookie' not in page.headers
        assert (await server.get('/static/dashboard.js')).code == 200
        socket = await server.connect()
        assert [m['type'] for m in await server.messages_until(socket, 'goals')] == ['hello', 'history', 'goals']
        socket.close()
    serve(LOOPBACK, test)


def test_subscriptions_held_from_the_first_page_to_the_last():
    async def test(server):
        first, second = await server.open_page(), await server.open_page()
        assert server.side.held.calls == ['start']
        server.side.samples.add((1.0, 0.25))
        samples = (await server.messages_until(second, 'samples'))[-1]   # a frame: on the loop, 30 a second
        assert samples['t'] == [1.0] and samples['position'] == [0.25]
        first.close()
        second.close()
        while server.side.held.calls != ['start', 'stop']:
            await asyncio.sleep(0.01)
    serve(LOOPBACK, test)


def test_requests_are_the_sides_table():
    async def test(server):
        socket = await server.open_page()
        assert await server.ask(socket, {'op': 'goal', 'setpoint': '0.5'}) == \
            {'type': 'reply', 'ok': True, 'op': 'goal', 'text': 'goal 0.5 sent'}
        reply = await server.ask(socket, {'op': 'goal', 'setpoint': 'abc'})
        assert not reply['ok'] and "'abc' is not a number" in reply['text']
        for request in ({'op': 'publish', 'topic': '/motor/servo'}, {'setpoint': 1}, ['goal'], 'goal', None,
                        {'op': ['goal']}):
            reply = await server.ask(socket, request)
            assert not reply['ok'] and 'unknown request' in reply['text'], request
        socket.write_message('not json')
        assert 'unknown request None' in (await server.messages_until(socket, 'reply'))[-1]['text']
        assert server.side.sent == [('goal', 0.5)]
        socket.close()
    serve(LOOPBACK, test)


def test_a_flood_is_limited_but_a_cancel_always_goes():
    async def test(server):
        server.dashboard.limit = RateLimit(clock=lambda: 0.0)   # all within one instant, however slow the run
        socket = await server.open_page()
        replies = [await server.ask(socket, {'op': 'goal', 'setpoint': 0.1}) for _ in range(8)]
        assert [r['ok'] for r in replies].count(True) == 5
        assert 'at most 5 a second' in replies[-1]['text']
        assert (await server.ask(socket, {'op': 'cancel'}))['ok']
        assert server.side.sent.count(('cancel',)) == 1 and server.side.sent.count(('goal', 0.1)) == 5
        socket.close()
    serve(LOOPBACK, test)


def test_a_blocking_request_runs_off_the_loop_and_its_failure_is_said():
    async def test(server):
        socket = await server.open_page()
        assert (await server.ask(socket, {'op': 'gain', 'name': 'kp', 'value': 2}))['text'] == 'kp set'
        reply = await server.ask(socket, {'op': 'gain', 'name': 'kp', 'value': 'boom'})
        assert not reply['ok'] and reply['text'] == 'failed: the service went away'
        assert server.side.sent == [('gain', False), ('gain', False)]
        socket.close()
    serve(LOOPBACK, test)


def test_bound_wider_without_the_token_page_files_and_socket_are_refused():
    async def test(server):
        for query in ('', '?token=', '?token=the-right-toke', '?token=the-right-token-', '?token=THE-RIGHT-TOKEN'):
            page = await server.get('/' + query)
            assert page.code == 403 and b'needs its token' in page.body, query
            assert 'Set-Cookie' not in page.headers
            assert (await server.get('/static/dashboard.js' + query)).code == 403, query
            assert (await server.refused_socket('/ws' + query)) == 403, query
        wrong = '%s=%s' % (server.dashboard.cookie, 'not-it')
        assert (await server.get('/', Cookie=wrong)).code == 403
        assert (await server.refused_socket(Cookie=wrong)) == 403
        assert server.side.held.calls == [] and server.side.sent == []
    serve(WIDER, test)


def test_bound_wider_the_token_admits_the_page_whose_cookie_admits_its_files():
    async def test(server):
        page = await server.get('/?token=' + TOKEN)
        assert page.code == 200
        cookie = page.headers['Set-Cookie']
        assert cookie.startswith('%s=%s;' % (server.dashboard.cookie, TOKEN))
        assert 'HttpOnly' in cookie and 'SameSite=Strict' in cookie
        jar = cookie.split(';')[0]
        assert (await server.get('/static/dashboard.js', Cookie=jar)).code == 200
        assert (await server.get('/', Cookie=jar)).code == 200
        for socket in (await server.connect('/ws?token=' + TOKEN), await server.connect(Cookie=jar)):
            hello = (await server.messages_until(socket, 'hello'))[-1]
            assert hello['limits'] == [-1.0, 1.0]
            assert (await server.ask(socket, {'op': 'cancel'}))['ok']
            socket.close()
        assert server.side.sent == [('cancel',), ('cancel',)]
    serve(WIDER, test)


def test_the_web_server_knows_sides_only_through_their_interface():
    """No isinstance and no controller names in the web server: what differs is behind ``side.RobotPage``."""
    tree = ast.parse(open(os.path.splitext(web_server.__file__)[0] + '.py').read())
    server = [n for n in tree.body if getattr(n, 'name', None) in ('Dashboard', '_handlers')]
    assert len(server) == 2
    names = set(web_server.CONTROLLERS)
    for part in server:
        for sub in ast.walk(part):
            assert not (isinstance(sub, ast.Name) and sub.id == 'isinstance'), 'isinstance in %s' % part.name
            assert not (isinstance(sub, ast.Constant) and sub.value in names), \
                '%r in %s' % (sub.value, part.name)


def test_every_controller_has_a_side():
    from tutorial_controller.ros1.dashboard import node
    spec = next(p for p in web_server.PARAMS if p.name == 'controller')
    assert sorted(node.SIDES) == sorted(web_server.CONTROLLERS) == ['air2', 'fuzzy', 'pid']
    assert all(spec.check(name) is None for name in node.SIDES) and spec.check('pi') is not None
    assert all(callable(build) and server for build, server in node.SIDES.values())
    assert node.PARAMS[:len(web_server.PARAMS)] == web_server.PARAMS


def test_same_origin_is_the_host_the_socket_was_sent_to():
    assert same_origin('http://localhost:8080', 'localhost:8080')
    assert same_origin('http://LocalHost:8080', 'localhost:8080')
    assert same_origin('https://robot.lan:8080', 'robot.lan:8080')
    assert not same_origin('http://evil.example', 'localhost:8080')
    assert not same_origin('http://localhost:8081', 'localhost:8080')   # another server on this machine
    assert not same_origin('http://localhost:8080.evil.example', 'localhost:8080')
    assert not same_origin('null', 'localhost:8080')                   # a sandboxed or file: page
    assert not same_origin('http://localhost:8080', None)


def test_the_socket_refuses_a_page_of_another_origin_and_takes_its_own():
    async def test(server):
        host = '127.0.0.1:%d' % server.port
        for origin in ('http://evil.example', 'http://127.0.0.1:%d' % (server.port + 1), 'null'):
            assert (await server.refused_socket(Origin=origin)) == 403, origin
        assert server.side.held.calls == []
        socket = await server.connect(Origin='http://' + host)
        assert [m['type'] for m in await server.messages_until(socket, 'goals')] == ['hello', 'history', 'goals']
        socket.close()
    serve(LOOPBACK, test)
