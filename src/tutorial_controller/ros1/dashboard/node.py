"""Node ``dashboard``: a web page with the servo's or AIR-2's experiment at a glance.

``roslaunch tutorial_controller tutorial.launch dashboard:=true`` (or fuzzycontrol.launch, air2.launch),
then open http://localhost:8080/. Or alone, next to a running controller:
``rosrun tutorial_controller dashboard _controller:=fuzzy`` (AIR-2: ``_controller:=air2 __ns:=air2``).

The web server is ``dashboard.server`` (tornado, shared with the ROS 2 node ``ros2.dashboard.node``); the
page (the package's web/) talks to it over one WebSocket. What a page shows and may send is its side
(``robot_page.RobotPage``: ``servo_page`` for 'pid' and 'fuzzy', ``air2_page`` for 'air2', chosen from
``SIDES``); the server knows only that interface. ROS callbacks hand their data to the pure models; the
server's own loop sends them on, about 30 frames a second, and only while a page is connected: with none,
the fast topics are not even subscribed. A page may send or cancel a goal of its action and (PID) set
kp/ki/kd, each request checked first against the server's own limits (``validation``); nothing else.
Bound wider than loopback, the page, its files and its WebSocket need a token (``access``); the WebSocket
refuses a page of another origin.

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
import signal
import socket
import sys

import rospy

from tutorial_controller.dashboard.access import Access
from tutorial_controller.dashboard.server import PARAMS as SERVER_PARAMS
from tutorial_controller.dashboard.server import USUAL_SERVERS, Dashboard
from tutorial_controller.params import ParamError
from tutorial_controller.ros1.dashboard import air2_page, servo_page
from tutorial_controller.ros1.node import bad_parameter, read_private
from tutorial_controller.ros1.tuning import TUNING_PARAM, Tuning


# ~controller -> (the side that serves its page, the controller's usual node name)
SIDES = {
    'pid': (servo_page.pid, USUAL_SERVERS['pid']),
    'fuzzy': (servo_page.fuzzy, USUAL_SERVERS['fuzzy']),
    'air2': (air2_page.Air2Page, USUAL_SERVERS['air2']),
}
PARAMS = SERVER_PARAMS + [TUNING_PARAM]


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
    dashboard = Dashboard(side, access, settings['bind'], settings['port'],
                          lambda text: rospy.logwarn('%s: %s', rospy.get_name(), text))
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
