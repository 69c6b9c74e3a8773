"""Node ``dashboard``: a web page with the servo's or AIR-2's experiment at a glance (issue 12).

``roslaunch tutorial_controller tutorial.launch dashboard:=true`` (or fuzzycontrol.launch, air2.launch),
then open http://localhost:8080/. Or alone, next to a running controller:
``rosrun tutorial_controller dashboard _controller:=fuzzy`` (AIR-2: ``_controller:=air2 __ns:=air2``).

The web server is tornado; the page (the package's web/, uPlot charts shipped with it) talks to it over
one WebSocket. ROS callbacks only hand their data to the pure models (``frames``, ``model``); the web
server's own loop sends them on, about 30 frames a second, and only while a page is connected: with none,
the fast topics are not even subscribed. The page can do only what is listed here, each request checked
first against the server's own limits (``validation``): send or cancel a goal of the configured action,
set the PID's kp/ki/kd through dynamic_reconfigure. No endpoint publishes a topic or sets a parameter
beyond that.

:ROS Parameters:
    ``~controller`` (str, 'pid'): 'pid' (action pid_control, gains through dynamic_reconfigure), 'fuzzy'
    (fuzzy_control) or 'air2' (air2_control, in the robot's namespace).
    ``~server`` (str, ''): the controller's node, whose params give the limits; '' = TutorialServer,
    FuzzyServer or air2_server.
    ``~port`` (int, 8080): TCP port; 0 = any free port. ``~url`` is set to the address served.
    ``~bind`` (str, '127.0.0.1'): address to listen on; anything wider than loopback is warned about
    (anyone who reaches it can drive the robot).
    ``~window`` (float, 20.0): s of the servo plot shown (ROS time).
:Subscribed topics (servo):
    ``/control/error`` (geometry_msgs/Vector3, read raw, in batches: samples timed back from their batch's
    arrival at the server's ``~rate``, ``frames.BatchTimes``) while a page is open; ``<action>/goal``,
    ``<action>/result``, ``<action>/status``.
:Subscribed topics (air2):
    ``ground_truth/odom`` (nav_msgs/Odometry) and ``air2_control/feedback`` while a page is open;
    ``air2_control/goal``, ``air2_control/result``, ``air2_control/status``.
"""
import json
import signal
import struct
import sys
import threading
import time

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus, GoalStatusArray

from tutorial_controller.dashboard import validation
from tutorial_controller.dashboard.frames import FRAME_RATE_HZ, BatchTimes, FrameBuffer
from tutorial_controller.dashboard.model import GoalLog, StepRecord, UnrolledPath, json_figures
from tutorial_controller.params import Param, ParamError, one_of, positive
from tutorial_controller.ros.tuning import TUNING_PARAM, Tuning, actions, readers
from tutorial_controller.ros.node import bad_parameter, read_private
from tutorial_controller.resources import package_file

STATE_NAMES = {value: name for name, value in vars(GoalStatus).items() if name.isupper()}
VECTOR3 = struct.Struct('<3d')
VECTOR3_MESSAGE_BYTES = 4 + VECTOR3.size   # on the wire: a 4-byte length, then the three float64s
METRICS_EVERY = 30          # frames between two step-metric updates (1 a second: a few ms each)
# /control/error is read in batches: rospy's reader woken once 4 messages wait (at 100 Hz, 25 times a
# second instead of 100: measured 4.0-4.2 % of a core with one page against 2.3-2.5 %), or 40 ms after it
# started waiting, so that the last samples of a goal are not held back. Batches of 8 cost about the
# same (2.4-2.6 %) and would leave the page 12 updates a second.
ERROR_BATCH_MESSAGES = 4
ERROR_BATCH_TIMEOUT = 0.04


def port_number(value):
    return None if 0 <= value <= 65535 else 'must be a TCP port in [0, 65535]'


PARAMS = [
    Param('controller', 'pid', str, one_of('pid', 'fuzzy', 'air2')),
    Param('server', '', str, None, "the controller's node; '' = the controller's usual name"),
    Param('port', 8080, int, port_number, 'TCP port; 0 = any free one'),
    Param('bind', '127.0.0.1', str, lambda v: None if v.strip() else 'must not be empty'),
    Param('window', 20.0, float, positive, 's of the servo plot'),
    TUNING_PARAM,
]
STATUS_FRESH_S = 2.0        # wall s: the server is up while its status (5 Hz) was heard within this
SERVERS = {'pid': 'TutorialServer', 'fuzzy': 'FuzzyServer', 'air2': 'air2_server'}


class Lazy(object):
    """Subscriptions held only while a page is connected: (topic, class, callback, queue size[, nodelay])."""

    def __init__(self, specs):
        self._specs, self._subs = specs, []

    def start(self):
        if not self._subs:
            self._subs = [rospy.Subscriber(spec[0], spec[1], spec[2], queue_size=spec[3],
                                           tcp_nodelay=spec[4] if len(spec) > 4 else True)
                          for spec in self._specs]

    def stop(self):
        for sub in self._subs:
            sub.unregister()
        self._subs = []

    def subscriber(self, topic):
        """The subscriber of ``topic`` while held, else None."""
        return next((sub for sub, spec in zip(self._subs, self._specs) if spec[0] == topic), None)


class ActionSide(object):
    """The action's client and the goal log fed by its goal, status and result topics."""

    def __init__(self, action, action_class, target_of, tuning):
        spec = action_class()
        self.name = rospy.resolve_name(action)
        self.client = actionlib.SimpleActionClient(action, action_class)
        # The client only sends and cancels; what the page shows comes from the server's topics below.
        # Tuned, its feedback subscription (every control step's feedback) goes.
        actions.drop_feedback(tuning, self.client)
        self._status_heard = None   # wall time of the last status message
        self.goals = GoalLog()
        self.changed = threading.Event()
        self._target_of = target_of
        # goals and results come at human rates: always heard, so a page opened later knows the last goal
        self._always = [
            rospy.Subscriber(action + '/goal', type(spec.action_goal), self._on_goal, queue_size=20),
            rospy.Subscriber(action + '/result', type(spec.action_result), self._on_result, queue_size=20)]
        self.lazy = [(action + '/status', GoalStatusArray, self._on_status, 2)]

    def _on_goal(self, msg):
        self.goals.on_goal(msg.goal_id.id, msg.goal_id.stamp.to_sec(), self._target_of(msg.goal))
        self.changed.set()

    def _on_status(self, msg):
        self._status_heard = time.monotonic()
        if self.goals.on_status([(s.goal_id.id, STATE_NAMES.get(s.status, str(s.status)), s.text)
                                 for s in msg.status_list]):
            self.changed.set()

    def _on_result(self, msg):
        if self.goals.on_result(msg.status.goal_id.id, STATE_NAMES.get(msg.status.status, str(msg.status.status)),
                                msg.status.text):
            self.changed.set()

    def server_up(self):
        """Whether the server's status was heard lately."""
        heard = self._status_heard
        return heard is not None and time.monotonic() - heard < STATUS_FRESH_S


class ServoSide(object):
    """The servo page: /control/error, the goals of pid_control or fuzzy_control, the PID's gains."""
    page = 'servo.html'

    def __init__(self, settings, server, tuning):
        from geometry_msgs.msg import Vector3
        from tutorial_controller.servo.server import SERVO_PARAMS
        if settings['controller'] == 'pid':
            from tutorial_controller.msg import TutorialAction as action_class, TutorialGoal as goal_class
            action = 'pid_control'
        else:
            from tutorial_controller.msg import FuzzyControlAction as action_class, FuzzyControlGoal as goal_class
            action = 'fuzzy_control'
        default_limits = next(p.default for p in SERVO_PARAMS if p.name == 'position_limits')
        self.limits = tuple(float(v) for v in rospy.get_param(server + '/position_limits', default_limits))
        self._goal_class = goal_class
        self.action = ActionSide(action, action_class, lambda goal: goal.position, tuning)
        self._tuning = tuning
        self.samples = FrameBuffer(('setpoint', 'position', 'error'))
        self.step = StepRecord()
        # one /control/error per control step of the server: its rate times the samples of a batch
        rate = float(rospy.get_param(server + '/rate', 100.0))
        self.batch_times = BatchTimes(1.0 / rate if rate > 0 else 0.01)
        # tuned, read raw: three float64s, unpacked here rather than through a genpy message at 100 Hz
        self._error_sub = ('/control/error', rospy.AnyMsg if tuning.enabled else Vector3, self._on_error, 50)
        self.lazy = Lazy(self.action.lazy + [self._error_sub])
        self.gains = Gains(server) if settings['controller'] == 'pid' else None
        self.config = {'page': 'servo', 'controller': settings['controller'], 'action': self.action.name,
                       'server': rospy.resolve_name(server), 'limits': self.limits, 'window': settings['window'],
                       'gains': self.gains is not None}

    def _on_error(self, msg):
        # Vector3 has no stamp: when its batch came, in ROS time (the clock is read without building a
        # rospy.Time where ROS time is the wall clock)
        t = time.time() if rospy.rostime.is_wallclock() else rospy.get_rostime().to_sec()
        if isinstance(msg, rospy.AnyMsg):
            raw = readers.raw_bytes(self._tuning, msg)
            if raw is None:
                return
            values = VECTOR3.unpack(raw)   # Vector3: setpoint, position, error
        else:
            values = (msg.x, msg.y, msg.z)
        self._keep(self.batch_times.add(t, values, time.monotonic()))

    def _keep(self, samples):
        for sample in samples:
            self.samples.add(sample)
            self.step.add(sample[0], sample[1], sample[2])

    def before_frame(self, frame_count):
        """On the web server's loop before each frame: the batch that is complete, and (at the first
        frame, then once a second: a reconnection makes a new socket) the batched reads."""
        self._keep(self.batch_times.flush(time.monotonic()))
        if frame_count % int(FRAME_RATE_HZ) == 1:
            sub = self.lazy.subscriber(self._error_sub[0])
            if sub is not None:
                readers.receive_batch(self._tuning, sub, ERROR_BATCH_MESSAGES * VECTOR3_MESSAGE_BYTES,
                                      ERROR_BATCH_TIMEOUT)

    def goal(self, request):
        position = validation.setpoint(request.get('setpoint'), self.limits)
        self.action.client.send_goal(self._goal_class(position=position))
        return 'goal %.4g rad sent' % position


class Air2Side(object):
    """The AIR-2 page: the unrolled path, desired and obtained body velocities, mode and phase, cmd_vel."""
    page = 'air2.html'

    def __init__(self, settings, server, tuning):
        from nav_msgs.msg import Odometry
        from tutorial_controller.air2.switcher import Switcher
        from tutorial_controller.msg import MotionControlAction, MotionControlActionFeedback, MotionControlGoal

        def server_param(name, default):
            return rospy.get_param(server + '/' + name, default)
        # the server's defaults where its launch sets nothing (air2.server.SERVER_PARAMS, config/air2.yaml)
        self.switcher = Switcher(server_param('linear_threshold', 0.002), server_param('angular_threshold', 0.005),
                                 server_param('max_linear_speed', 0.1), server_param('max_angular_speed', 0.2))
        self._goal_class = MotionControlGoal
        self.action = ActionSide('air2_control', MotionControlAction,
                                 lambda goal: [goal.x_dot, goal.y_dot, goal.theta_dot], tuning)
        self.samples = FrameBuffer(('x_dot', 'y_dot', 'theta_dot'))
        self.path = UnrolledPath(float(server_param('tank_radius', 7.5)))
        self._feedback_lock = threading.Lock()
        self.feedback = None
        self.lazy = Lazy(self.action.lazy + [('ground_truth/odom', Odometry, self._on_truth, 20),
                                             ('air2_control/feedback', MotionControlActionFeedback,
                                              self._on_feedback, 5)])
        self.gains = None
        self.config = {'page': 'air2', 'controller': 'air2', 'action': self.action.name,
                       'server': rospy.resolve_name(server),
                       'max_linear_speed': self.switcher.max_linear_speed,
                       'max_angular_speed': self.switcher.max_angular_speed,
                       'tank_radius': self.path.tank_radius}

    def _on_truth(self, msg):
        twist, position = msg.twist.twist, msg.pose.pose.position
        self.samples.add((msg.header.stamp.to_sec(), twist.linear.x, twist.linear.y, twist.angular.z))
        self.path.add(position.x, position.y, position.z)

    def _on_feedback(self, msg):
        fb = msg.feedback
        with self._feedback_lock:
            self.feedback = {'mode': fb.mode, 'phase': fb.phase, 'xi_R': [fb.x_dot, fb.y_dot, fb.theta_dot]}

    def latest_feedback(self):
        with self._feedback_lock:
            feedback, self.feedback = self.feedback, None
            return feedback

    def goal(self, request):
        x_dot, y_dot, theta_dot = validation.cmd_vel(request.get('x_dot'), request.get('y_dot'),
                                                     request.get('theta_dot'), self.switcher)
        self.action.client.send_goal(self._goal_class(x_dot=x_dot, y_dot=y_dot, theta_dot=theta_dot))
        return 'cmd_vel (%.4g m/s, %.4g m/s, %.4g rad/s) sent' % (x_dot, y_dot, theta_dot)


class Gains(object):
    """The PID's gains through dynamic_reconfigure: the values the server reports back (its
    parameter_updates), and the ranges it describes. The client connects in the background."""

    def __init__(self, server):
        self.server = server
        self.client = None
        self.reported = None
        self.ranges = {}
        self.changed = threading.Event()
        threading.Thread(target=self._connect, name='dynamic_reconfigure', daemon=True).start()

    def _connect(self):
        import dynamic_reconfigure.client
        while not rospy.is_shutdown():
            try:
                client = dynamic_reconfigure.client.Client(self.server, timeout=5.0, config_callback=self._on_config)
            except rospy.ROSException:
                continue   # the server is not up yet
            descriptions = None
            while descriptions is None and not rospy.is_shutdown():
                descriptions = client.get_parameter_descriptions(timeout=5.0)
            self.ranges = {d['name']: (float(d['min']), float(d['max'])) for d in descriptions or ()
                           if d['name'] in ('kp', 'ki', 'kd')}
            self.client = client
            self.changed.set()
            return

    def _on_config(self, config):
        self.reported = {name: config[name] for name in ('kp', 'ki', 'kd') if name in config}
        self.changed.set()

    def set(self, request):
        """Blocking (a service call): run off the web server's loop."""
        if self.client is None:
            raise validation.InputError('the gains are not available yet (no dynamic_reconfigure server %s)'
                                        % self.server)
        name, value = validation.gain(request.get('name'), request.get('value'), self.ranges)
        answer = self.client.update_configuration({name: value})
        return '%s set; the server reports %g' % (name, answer[name])


class Dashboard(object):
    """The web server: the page, its static files and the WebSocket; frames while pages are connected."""

    def __init__(self, settings, side):
        import tornado.ioloop
        import tornado.web
        self.settings, self.side = settings, side
        self.loop = tornado.ioloop.IOLoop.current()
        self.clients = set()
        self.limit = validation.RateLimit()
        self._frames = tornado.ioloop.PeriodicCallback(self._frame, 1000.0 / FRAME_RATE_HZ)
        self._frame_count = 0
        self._metrics_version = None
        web = package_file('web')
        page_handler, socket_handler = _handlers()
        self.app = tornado.web.Application([
            (r'/', page_handler, {'path': web, 'page': side.page}),
            (r'/ws', socket_handler, {'dashboard': self}),
            (r'/static/(.*)', tornado.web.StaticFileHandler, {'path': web}),
        ])

    def listen(self):
        import tornado.httpserver
        import tornado.netutil
        sockets = tornado.netutil.bind_sockets(self.settings['port'], self.settings['bind'])
        tornado.httpserver.HTTPServer(self.app).add_sockets(sockets)
        port = sockets[0].getsockname()[1]
        host = self.settings['bind'] if ':' not in self.settings['bind'] else '[%s]' % self.settings['bind']
        url = 'http://%s:%d/' % ('localhost' if host == '127.0.0.1' else host, port)
        rospy.set_param('~url', url)
        if validation.wider_than_loopback(self.settings['bind']):
            rospy.logwarn('%s: listening on %s, wider than this machine: anyone who reaches port %d can drive '
                          'the robot (bind:=127.0.0.1 keeps it local)', rospy.get_name(), self.settings['bind'], port)
        rospy.loginfo('%s: %s page on %s', rospy.get_name(), self.side.config['page'], url)
        return url

    # --- connections (on the loop) -----------------------------------------------------------------
    def opened(self, client):
        if not self.clients:
            self.side.lazy.start()
            self._frames.start()
        self.clients.add(client)
        self._send(client, dict(self.side.config, type='hello'))
        self._send(client, dict(self.side.samples.columns(self.side.samples.snapshot()), type='history'))
        if isinstance(self.side, Air2Side):
            self._send(client, {'type': 'path', 'points': self.side.path.snapshot(), 'reset': True})
        self._send(client, self._goals_message())
        if self.side.gains is not None:
            self._send(client, self._gains_message())

    def closed(self, client):
        self.clients.discard(client)
        if not self.clients:
            self._frames.stop()
            self.side.lazy.stop()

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

    # --- frames (on the loop, FRAME_RATE_HZ while a page is open) ------------------------------------
    def _goals_message(self):
        return {'type': 'goals', 'goals': self.side.action.goals.snapshot(), 'server_up': self.side.action.server_up()}

    def _gains_message(self):
        gains = self.side.gains
        return {'type': 'gains', 'reported': gains.reported, 'ranges': gains.ranges}

    def _frame(self):
        side = self.side
        self._frame_count += 1
        if isinstance(side, ServoSide):
            side.before_frame(self._frame_count)
        samples, restarted = side.samples.take()
        if restarted:
            self.broadcast({'type': 'reset', 'why': 'ROS time jumped back (simulator restarted)'})
            if isinstance(side, Air2Side):
                side.path.clear()
        if samples:
            self.broadcast(dict(side.samples.columns(samples), type='samples'))
        if isinstance(side, Air2Side):
            points = side.path.take()
            if points or restarted:
                self.broadcast({'type': 'path', 'points': points, 'reset': restarted})
            feedback = side.latest_feedback()
            if feedback:
                self.broadcast(dict(feedback, type='feedback'))
        if side.action.changed.is_set() or self._frame_count % int(FRAME_RATE_HZ) == 0:
            side.action.changed.clear()
            self.broadcast(self._goals_message())
        if side.gains is not None and side.gains.changed.is_set():
            side.gains.changed.clear()
            self.broadcast(self._gains_message())
        if isinstance(side, ServoSide) and self._frame_count % METRICS_EVERY == 0 \
                and side.step.version != self._metrics_version:
            self._metrics_version = side.step.version
            self.broadcast({'type': 'metrics', 'figures': json_figures(side.step.figures())})

    # --- requests --------------------------------------------------------------------------------------
    async def request(self, client, message):
        """One request of a page; the answer goes to that page only."""
        op = message.get('op') if isinstance(message, dict) else None
        try:
            if op in ('goal', 'gain'):   # never a cancel: STOP must always get through
                self.limit.check({'goal': 'goal', 'gain': 'gain change'}[op])
            if op == 'goal':
                text = self.side.goal(message)
            elif op == 'cancel':
                self.side.action.client.cancel_all_goals()
                text = 'cancel sent'
            elif op == 'gain' and self.side.gains is not None:
                text = await self.loop.run_in_executor(None, self.side.gains.set, message)
            else:
                raise validation.InputError('unknown request %r' % (op,))
            self._send(client, {'type': 'reply', 'ok': True, 'op': op, 'text': text})
        except validation.InputError as error:
            self._send(client, {'type': 'reply', 'ok': False, 'op': op, 'text': str(error)})
        except Exception as error:   # e.g. the reconfigure service went away mid-call
            rospy.logwarn('%s: request %r failed: %s', rospy.get_name(), op, error)
            self._send(client, {'type': 'reply', 'ok': False, 'op': op, 'text': 'failed: %s' % error})


def _handlers():
    """The tornado handler classes (tornado is imported only by a running dashboard)."""
    import os
    import tornado.web
    import tornado.websocket

    class Page(tornado.web.RequestHandler):
        def initialize(self, path, page):
            self.file = os.path.join(path, page)

        def get(self):
            self.set_header('Content-Type', 'text/html; charset=utf-8')
            self.set_header('Cache-Control', 'no-store')
            with open(self.file, 'rb') as stream:
                self.write(stream.read())

    class Socket(tornado.websocket.WebSocketHandler):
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

    return Page, Socket


def main():
    # rospy's own SIGINT handler does not get the tornado loop to stop (measured: the node ran on after
    # SIGINT until roslaunch escalated), so this node handles the signals itself
    rospy.init_node('dashboard', disable_signals=True)
    try:
        settings = read_private(PARAMS)
    except ParamError as error:
        bad_parameter(error)
    server = settings['server'] or SERVERS[settings['controller']]
    tuning = Tuning(settings['transport_tuning'])
    side = (Air2Side if settings['controller'] == 'air2' else ServoSide)(settings, server, tuning)
    dashboard = Dashboard(settings, side)
    try:
        dashboard.listen()
    except OSError as error:
        rospy.logfatal('%s: cannot listen on %s:%d: %s', rospy.get_name(), settings['bind'], settings['port'], error)
        sys.exit(1)
    def stop(signum, _frame):
        dashboard.loop.add_callback_from_signal(dashboard.loop.stop)
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, stop)
    rospy.on_shutdown(lambda: dashboard.loop.add_callback(dashboard.loop.stop))   # e.g. rosnode kill
    try:
        dashboard.loop.start()
    finally:
        rospy.signal_shutdown('dashboard stopped')
