"""The dashboard's web server (pure: tornado, no middleware), shared by the rospy node
(``ros1.dashboard.node``) and the rclpy one (``ros2.dashboard.node``).

``Dashboard(side, access, bind, port, warn)`` serves one side (``robot_page.RobotPage``: the servo's or
AIR-2's page, built by the middleware's side) on tornado: its page, the static files of the package's web/
(uPlot charts shipped with it) and one WebSocket, each admitted by ``access`` (``access.Access``: the token
rule); the WebSocket also refuses a page of another origin (``access.same_origin``). The side's callbacks
hand their data to the pure models; this server's own loop sends them on, about 30 frames a second, and
only while a page is connected (the side holds the fast topics only then). A page's requests are the
side's table (``side.requests``), rate-limited (``validation.RateLimit``), a blocking one run off the loop.

``PARAMS`` are the node's parameters on both flavours (the rospy node adds its transport tuning).
"""
import json
import os

import tornado.httpserver
import tornado.ioloop
import tornado.netutil
import tornado.web
import tornado.websocket

from tutorial_controller.dashboard import validation
from tutorial_controller.dashboard.access import same_origin, token_problem
from tutorial_controller.dashboard.frames import FRAME_RATE_HZ
from tutorial_controller.params import Param, one_of, positive
from tutorial_controller.resources import package_file

CONTROLLERS = ('pid', 'fuzzy', 'air2')
# each controller's usual node name, whose parameters give the limits (and the PID's gains)
USUAL_SERVERS = {'pid': 'TutorialServer', 'fuzzy': 'FuzzyServer', 'air2': 'air2_server'}


def port_number(value):
    return None if 0 <= value <= 65535 else 'must be a TCP port in [0, 65535]'


PARAMS = [
    Param('controller', 'pid', str, one_of(*CONTROLLERS)),
    Param('server', '', str, None, "the controller's node; '' = the controller's usual name"),
    Param('port', 8080, int, port_number, 'TCP port; 0 = any free one'),
    Param('bind', '127.0.0.1', str, lambda v: None if v.strip() else 'must not be empty'),
    Param('token', '', str, token_problem, "the page's token; '' = none on loopback, random when wider"),
    Param('window', 20.0, float, positive, 's of the servo plot'),
]
REFUSED = ('This dashboard needs its token: open the address it printed to its log when it started '
           '(http://host:port/?token=...).\n')


class Dashboard(object):
    """The web server of one side (``side.RobotPage``): its page, the static files and the WebSocket, each
    admitted by ``access`` (``access.Access``); frames while pages are connected."""

    def __init__(self, side, access, bind='127.0.0.1', port=0, warn=print):
        self.side, self.access, self.bind, self.port, self.warn = side, access, bind, port, warn
        self.cookie = None   # the token's cookie, named once the port is known
        self.http_server = None
        self.loop = tornado.ioloop.IOLoop.current()
        self.clients = set()
        self.limit = validation.RateLimit()
        self._frames = tornado.ioloop.PeriodicCallback(self._frame, 1000.0 / FRAME_RATE_HZ)
        self._frame_count = 0
        web = package_file('web')
        page_handler, static_handler, socket_handler = _handlers()
        self.app = tornado.web.Application([
            (r'/', page_handler, {'dashboard': self, 'path': web, 'page': side.page}),
            (r'/ws', socket_handler, {'dashboard': self}),
            (r'/static/(.*)', static_handler, {'dashboard': self, 'path': web}),
        ])

    def listen(self):
        """Listens on ``bind``:``port``; returns the port (the one chosen when ``port`` is 0)."""
        sockets = tornado.netutil.bind_sockets(self.port, self.bind)
        self.http_server = tornado.httpserver.HTTPServer(self.app)
        self.http_server.add_sockets(sockets)
        self.port = sockets[0].getsockname()[1]
        self.cookie = self.access.cookie_name(self.port)
        return self.port

    def admits(self, handler):
        """Whether an HTTP request (page, file or WebSocket) brings the token, as argument or cookie."""
        return self.access.admits(handler.get_query_argument('token', None), handler.get_cookie(self.cookie))

    # --- connections (on the loop) -----------------------------------------------------------------
    def opened(self, client):
        if not self.clients:
            self.side.start()
            self._frames.start()
        self.clients.add(client)
        for message in self.side.opening():
            self._send(client, message)

    def closed(self, client):
        self.clients.discard(client)
        if not self.clients:
            self._frames.stop()
            self.side.stop()

    def _send(self, client, message):
        try:
            client.write_message(json.dumps(message))
        except Exception:   # a tab that went away: its close comes next
            pass

    def broadcast(self, message):
        text = json.dumps(message)
        for client in list(self.clients):
            try:
                client.write_message(text)
            except Exception:
                pass

    def _frame(self):
        self._frame_count += 1
        for message in self.side.frame(self._frame_count):
            self.broadcast(message)

    # --- requests --------------------------------------------------------------------------------------
    async def request(self, client, message):
        """One request of a page (``side.requests``); the answer goes to that page only."""
        op = None
        try:
            try:
                op = message['op']
                request = self.side.requests[op]
            except (KeyError, TypeError):   # not a JSON object, no op, or none the side has
                raise validation.InputError('unknown request %r' % (op,))
            if request.limit is not None:
                self.limit.check(request.limit)
            if request.blocking:
                text = await self.loop.run_in_executor(None, request.handler, message)
            else:
                text = request.handler(message)
            self._send(client, {'type': 'reply', 'ok': True, 'op': op, 'text': text})
        except validation.InputError as error:
            self._send(client, {'type': 'reply', 'ok': False, 'op': op, 'text': str(error)})
        except Exception as error:   # e.g. the reconfigure service went away mid-call
            self.warn('request %r failed: %s' % (op, error))
            self._send(client, {'type': 'reply', 'ok': False, 'op': op, 'text': 'failed: %s' % error})


def _handlers():
    """The tornado handler classes (tornado is imported only by a running dashboard)."""


    class Admitted(object):
        """Refuses a request without the token (403) before its handler runs."""

        def prepare(self):
            if not self.dashboard.admits(self):
                self.set_status(403)
                self.set_header('Content-Type', 'text/plain; charset=utf-8')
                self.finish(REFUSED)

    class Page(Admitted, tornado.web.RequestHandler):
        def initialize(self, dashboard, path, page):
            self.dashboard, self.file = dashboard, os.path.join(path, page)

        def get(self):
            if self.dashboard.access.required:   # the page's own files then come with it
                self.set_cookie(self.dashboard.cookie, self.dashboard.access.token, httponly=True,
                                samesite='Strict')
            self.set_header('Content-Type', 'text/html; charset=utf-8')
            self.set_header('Cache-Control', 'no-store')
            with open(self.file, 'rb') as stream:
                self.write(stream.read())

    class Static(Admitted, tornado.web.StaticFileHandler):
        def initialize(self, dashboard, path):
            self.dashboard = dashboard
            super(Static, self).initialize(path)

    class Socket(Admitted, tornado.websocket.WebSocketHandler):
        def initialize(self, dashboard):
            self.dashboard = dashboard

        def check_origin(self, origin):
            # a page of another site open in the same browser must not drive the robot (tornado answers
            # 403 when this is false); the token alone would not stop it on loopback, where none is needed
            return same_origin(origin, self.request.headers.get('Host'))

        def open(self):
            self.set_nodelay(True)
            self.dashboard.opened(self)

        async def on_message(self, text):
            try:
                message = json.loads(text)
            except ValueError:
                message = None
            await self.dashboard.request(self, message)

        def on_close(self):
            self.dashboard.closed(self)

    return Page, Static, Socket
