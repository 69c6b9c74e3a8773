"""Node ``dashboard``: a web page with the servo's or AIR-2's experiment at a glance.

``roslaunch tutorial_controller tutorial.launch dashboard:=true`` (or fuzzycontrol.launch, air2.launch),
then open http://localhost:8080/. Or alone, next to a running controller:
``rosrun tutorial_controller dashboard _controller:=fuzzy`` (AIR-2: ``_controller:=air2 __ns:=air2``).

The web server is tornado; the page (the package's web/, uPlot charts shipped with it) talks to it over
one WebSocket. What a page shows and may send is its side (``side.RobotPage``: ``servo_page`` for 'pid' and
'fuzzy', ``air2_page`` for 'air2', chosen from ``SIDES``); the server here knows only that interface.
ROS callbacks hand their data to the pure models; the server's own loop sends them on, about 30 frames a
second, and only while a page is connected: with none, the fast topics are not even subscribed. A page
may send or cancel a goal of its action and (PID) set kp/ki/kd, each request checked first against the
server's own limits (``validation``); nothing else. Bound wider than loopback, the page, its files and
its WebSocket need a token (``access``).

:ROS Parameters:
    ``~controller`` (str, 'pid'): 'pid' (action pid_control, gains through dynamic_reconfigure), 'fuzzy'
    (fuzzy_control) or 'air2' (air2_control, in the robot's namespace).
    ``~server`` (str, ''): the controller's node, whose params give the limits; '' = TutorialServer,
    FuzzyServer or air2_server.
    ``~port`` (int, 8080): TCP port; 0 = any free port.
    ``~bind`` (str, '127.0.0.1'): address to listen on. Wider than loopback (0.0.0.0, a LAN address),
    the dashboard requires a token.
    ``~token`` (str, ''): the token the page needs, at least 8 characters; '' = none on loopback, a
    random one at each start (printed once to the log, in the address to open) when bound wider.
    ``~window`` (float, 20.0): s of the servo plot shown (ROS time).
    ``~transport_tuning`` (bool, true): the rospy transport tuning (``ros1.tuning``); false: public API only.
:Parameters set:
    ``url``: the address served, with its token when one is needed.
:Subscribed topics (servo):
    ``/control/error`` (geometry_msgs/Vector3, read raw, in batches: samples timed back from their batch's
    arrival at the server's ``~rate``, ``frames.BatchTimes``) while a page is open; ``<action>/goal``,
    ``<action>/result``, ``<action>/status``.
:Subscribed topics (air2):
    ``ground_truth/odom`` (nav_msgs/Odometry) and ``air2_control/feedback`` while a page is open;
    ``air2_control/goal``, ``air2_control/result``, ``air2_control/status``.
"""
import json
import os
import signal
import socket
import sys

import rospy
import tornado.httpserver
import tornado.ioloop
import tornado.netutil
import tornado.web
import tornado.websocket

from tutorial_controller.dashboard import validation
from tutorial_controller.dashboard.access import Access, token_problem
from tutorial_controller.dashboard.frames import FRAME_RATE_HZ
from tutorial_controller.params import Param, ParamError, one_of, positive
from tutorial_controller.resources import package_file
from tutorial_controller.ros1.dashboard import air2_page, servo_page
from tutorial_controller.ros1.node import bad_parameter, read_private
from tutorial_controller.ros1.tuning import TUNING_PARAM, Tuning


# ~controller -> (the side that serves its page, the controller's usual node name)
SIDES = {
    'pid': (servo_page.pid, 'TutorialServer'),
    'fuzzy': (servo_page.fuzzy, 'FuzzyServer'),
    'air2': (air2_page.Air2Page, 'air2_server'),
}


def port_number(value):
    return None if 0 <= value <= 65535 else 'must be a TCP port in [0, 65535]'


PARAMS = [
    Param('controller', 'pid', str, one_of(*SIDES)),
    Param('server', '', str, None, "the controller's node; '' = the controller's usual name"),
    Param('port', 8080, int, port_number, 'TCP port; 0 = any free one'),
    Param('bind', '127.0.0.1', str, lambda v: None if v.strip() else 'must not be empty'),
    Param('token', '', str, token_problem, "the page's token; '' = none on loopback, random when wider"),
    Param('window', 20.0, float, positive, 's of the servo plot'),
    TUNING_PARAM,
]
REFUSED = ('This dashboard needs its token: open the address it printed to its log when it started '
           '(http://host:port/?token=...).\n')


class Dashboard(object):
    """The web server of one side (``side.RobotPage``): its page, the static files and the WebSocket, each
    admitted by ``access`` (``access.Access``); frames while pages are connected."""

    def __init__(self, side, access, bind='127.0.0.1', port=0):
        self.side, self.access, self.bind, self.port = side, access, bind, port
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
            rospy.logwarn('%s: request %r failed: %s', rospy.get_name(), op, error)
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
        # tornado's default check_origin stays: a page of another site cannot drive the robot
        def initialize(self, dashboard):
            self.dashboard = dashboard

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


def main():
    # rospy's own SIGINT handler does not stop the tornado loop, so this node handles the signals itself
    rospy.init_node('dashboard', disable_signals=True)
    try:
        settings = read_private(PARAMS)
    except ParamError as error:
        bad_parameter(error)
    build, usual_server = SIDES[settings['controller']]
    side = build(settings, settings['server'] or usual_server, Tuning(settings['transport_tuning']))
    access = Access(settings['bind'], settings['token'])
    dashboard = Dashboard(side, access, settings['bind'], settings['port'])
    try:
        port = dashboard.listen()
    except OSError as error:
        rospy.logfatal('%s: cannot listen on %s:%d: %s', rospy.get_name(), settings['bind'], settings['port'], error)
        sys.exit(1)
    rospy.set_param('~url', access.url(settings['bind'], port, socket.gethostname()))
    rospy.loginfo('%s: %s', rospy.get_name(),
                  access.announcement(side.config['page'], settings['bind'], port, socket.gethostname()))

    def stop(signum, _frame):
        dashboard.loop.add_callback_from_signal(dashboard.loop.stop)
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, stop)
    rospy.on_shutdown(lambda: dashboard.loop.add_callback(dashboard.loop.stop))   # e.g. rosnode kill
    try:
        dashboard.loop.start()
    finally:
        rospy.signal_shutdown('dashboard stopped')
