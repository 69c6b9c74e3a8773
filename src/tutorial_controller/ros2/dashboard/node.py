"""Node ``dashboard`` on rclpy: the servo's or AIR-2's experiment at a glance in a browser, the same page,
panels, checks and token rule as the rospy node (``ros1.dashboard.node``) from the same web server
(``dashboard.server``)::

    tools/ros2_env.sh python -m tutorial_controller.ros2.launch tutorial dashboard:=true    # http://localhost:8080/
    tools/ros2_env.sh python -m tutorial_controller.ros2.dashboard.node --ros-args -p controller:=fuzzy

What a page shows and may send is its side (``servo_page`` for 'pid' and 'fuzzy', ``air2_page`` for 'air2',
in the robot's namespace); the node's callbacks run on an executor thread of their own and only hand their
data to the pure models, the web server's loop (asyncio, the main thread) sends them on while a page is
connected. The controller's limits come from its parameters, read once it is up (the node waits for its
parameter services, saying so every ``SERVER_WAIT_S``); the PID's gains are its live parameters.

:ROS Parameters:
    ``use_sim_time`` (bool, false): ROS 2's own switch; true times the servo's plot by /clock.
"""
import asyncio
import socket
import sys
import threading

from tutorial_controller.dashboard.access import Access
from tutorial_controller.dashboard.server import PARAMS, USUAL_SERVERS, Dashboard
from tutorial_controller.params import ParamError, documented
from tutorial_controller.ros2.dashboard import air2_page, servo_page
from tutorial_controller.ros2.node import STOP, bad_parameter, exit_now, finish, spin_in_background, start
from tutorial_controller.ros2.params import declare
from tutorial_controller.ros2.server_parameters import ServerParameters

if __doc__:   # absent under python -OO
    __doc__ += documented(PARAMS)

SIDES = {'pid': servo_page.pid, 'fuzzy': servo_page.fuzzy, 'air2': air2_page.Air2Page}
SERVER_WAIT_S = 5.0   # wall s between the "waiting for the server" lines


def server_parameters(node, server):
    """The server's ``ServerParameters`` once its services are up; None when a stop came first."""
    parameters = ServerParameters(node, server)
    while not STOP.requested.is_set() and node.context.ok():
        if parameters.wait_until_up(SERVER_WAIT_S):
            return parameters
        node.get_logger().info('waiting for the server %s (its parameter services)' % server)
    return None


async def serve(node, side, settings):
    """The web server until a stop signal: a thread waits for it and stops the loop (no polling)."""
    access = Access(settings['bind'], settings['token'])
    dashboard = Dashboard(side, access, settings['bind'], settings['port'], node.get_logger().warning)
    try:
        port = dashboard.listen()
    except OSError as error:
        node.get_logger().fatal('cannot listen on %s:%d: %s' % (settings['bind'], settings['port'], error))
        return 1
    node.get_logger().info(access.announcement(side.config['page'], settings['bind'], port, socket.gethostname()))
    loop, stopped = asyncio.get_running_loop(), asyncio.Event()
    threading.Thread(target=lambda: (STOP.requested.wait(), loop.call_soon_threadsafe(stopped.set)),
                     name='stop', daemon=True).start()
    await stopped.wait()
    dashboard.http_server.stop()
    side.stop()
    return 0


def main(argv=None):
    node = start('dashboard', argv)
    try:
        settings = declare(node, PARAMS)
    except ParamError as error:
        bad_parameter(node, error)
    spin_in_background(node)
    status = 0
    try:
        parameters = server_parameters(node, settings['server'] or USUAL_SERVERS[settings['controller']])
        if parameters is not None:
            side = SIDES[settings['controller']](node, settings, parameters)
            status = asyncio.run(serve(node, side, settings))
    finally:
        finish(node, status)
    exit_now(status)


if __name__ == '__main__':
    main(sys.argv)
