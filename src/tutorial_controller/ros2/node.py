"""Node start-up on rclpy, the same for every rclpy node of the package, as ``ros1.node`` is on rospy:
parameters declared from the specs and validated once (``ros2.params``); one answer to nonsense
(``bad_parameter``: one FATAL line naming the parameter, then exit status ``params.BAD_PARAMETER_EXIT``);
a bounded stop (``Stop``: SIGINT/SIGTERM end the node's loop, which says its last lines and shuts rclpy
down; the exit watchdog ends the process with status 1 if the node's own stop is not done within
``SHUTDOWN_DEADLINE`` wall s, and with the node's status if rclpy's teardown of its DDS entities is not
done ``TEARDOWN_DEADLINE`` wall s after that began: ``process.exit_watchdog``).

``start(name, argv)`` makes the node; ``spin_in_background(node)`` runs its callbacks on a thread of their
own (the main thread keeps the simulators' loop, or waits for the stop: ``spin_until_stopped``);
``finish(node, status)`` tears down (bounded), ``exit_now`` ends the process. ``stamp(ns)`` and ``nanoseconds(stamp)`` convert between integer nanoseconds
and builtin_interfaces/Time.
"""
import os
import re
import signal
import sys
import threading
import traceback

import rclpy
from builtin_interfaces.msg import Time
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from tutorial_controller.control.realtime import policy_of, use_round_robin
from tutorial_controller.params import BAD_PARAMETER_EXIT
from tutorial_controller.process import exit_watchdog
from tutorial_controller.ros2 import params_file


SHUTDOWN_DEADLINE = 2.0   # wall s from SIGINT/SIGTERM to the end of the node's own stop (a server's results)
# Wall s for rclpy's teardown (the executor threads, the node's DDS entities, the context): on a busy
# machine a simulator's first DDS entity took seconds to destroy, its work all done (docs/ros2.md).
TEARDOWN_DEADLINE = 2.5
CALLBACK_ERROR_LOG_S = 5.0   # wall s between the lines of callbacks that raise
RCL_LOCATION = re.compile(r', at /\S+:\d+')   # rcl's source locations in its error text
PARAMETER_NAMED = re.compile(r'^~([\w.]+)')    # a ParamError's parameter


class Stop(object):
    """SIGINT and SIGTERM, handled in Python rather than by rclpy's own handlers (which shut the context down
    at once, so that the node's last log lines, such as a simulator's run summary, fail to reach /rosout):
    the handler sets ``requested`` and starts the exit watchdog; the main thread, in the loop (``running``)
    or waiting on ``requested`` (``spin_until_stopped``: a lock wait, which a signal interrupts), ends the
    node. One per process (``STOP``), as signal handlers are."""

    def __init__(self):
        self.requested = threading.Event()

    def install(self, deadline=SHUTDOWN_DEADLINE):
        for signum in (signal.SIGINT, signal.SIGTERM):
            signal.signal(signum, self._handler(deadline))

    def _handler(self, deadline):
        def handler(signum, frame):
            exit_watchdog.start(deadline, signum)
            self.requested.set()
        return handler


STOP = Stop()


def start(name, argv=None, namespace=None):
    """rclpy initialised on ``argv`` (``--ros-args`` included), without its signal handlers (``Stop``),
    and the node. A params file (``--params-file``) that is not one (``params_file.load``), or that rcl
    cannot read, ends the process with one line naming it and exit status 2."""
    STOP.install()
    argv = argv if argv is not None else sys.argv
    files = params_file.paths(argv)
    try:
        for path in files:
            params_file.load(path)
        rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)
    except Exception as error:   # rcl's RCLError has no public class; only a params file is answered here
        if not files:
            raise
        print('%s: bad params file: %s' % (name, RCL_LOCATION.sub('', ' '.join(str(error).split()))), file=sys.stderr)
        exit_now(BAD_PARAMETER_EXIT)
    return Node(name, namespace=namespace, automatically_declare_parameters_from_overrides=False)


def running(node):
    """The loop's test: False once a stop signal came or rclpy's context is down."""
    requested, ok = STOP.requested.is_set, node.context.ok
    return lambda: ok() and not requested()


def spin_until_stopped(node):
    """The node's callbacks on their thread, until a stop signal (or rclpy's shutdown)."""
    spin_in_background(node)
    wait_until_stopped(node)


def wait_until_stopped(node):
    """Until a stop signal (or rclpy's shutdown)."""
    while node.context.ok() and not STOP.requested.wait(0.5):
        pass


def bad_parameter(node, error, argv=None):
    """Ends the node for a parameter it cannot run with (``error``: a ParamError or ValueError), naming the
    params file the value came from, if one did."""
    named = PARAMETER_NAMED.match(str(error))
    path = named and params_file.source(argv if argv is not None else sys.argv, node.get_fully_qualified_name(),
                                        named.group(1))
    node.get_logger().fatal('bad parameter: %s%s' % (error, ' (from %s)' % path if path else ''))
    finish(node, BAD_PARAMETER_EXIT)
    exit_now(BAD_PARAMETER_EXIT)


def exit_now(status=0):
    """Ends the process once the node has stopped cleanly (``finish``): the interpreter's own teardown
    after that (its modules, the middleware's static objects) took 0.18 s on an idle machine and seconds
    on a busy one, out of the exit watchdog's reach (its thread is gone by then)."""
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)


class Spinner(object):
    """An executor for ``node`` on a thread of its own, until ``stop()``: the thread leaves the executor
    before it is shut down (an executor shut down while its thread waits in it raises in that thread), and
    is joined (one still in rclpy's wait as the interpreter exits aborts the process). A callback that
    raises is logged (its traceback, at most once per ``CALLBACK_ERROR_LOG_S``) and the node's callbacks
    run on, as rospy's do: rclpy's spin would end the thread, and with it every answer of the node (a
    server's goals, its parameters) while the process looked alive."""

    def __init__(self, node):
        self.executor = SingleThreadedExecutor(context=node.context)
        self.executor.add_node(node)
        self._logger = node.get_logger()
        self._stop = threading.Event()
        self.thread = threading.Thread(target=self._spin, name='rclpy executor', daemon=True)
        self.thread.start()

    def _spin(self):
        while not self._stop.is_set():
            try:
                self.executor.spin_once(timeout_sec=0.1)
            except ExternalShutdownException:
                return
            except Exception:
                if not self.executor.context.ok():
                    return
                self._logger.error('a callback raised; the others run on:\n%s' % traceback.format_exc().strip(),
                                   throttle_duration_sec=CALLBACK_ERROR_LOG_S)

    def stop(self, timeout=TEARDOWN_DEADLINE / 2):
        self._stop.set()
        self.thread.join(timeout)
        self.executor.shutdown(timeout_sec=0)


_spinners = []


def spin_in_background(node):
    """The node's callbacks (subscriptions, parameter services) on a thread of their own, until ``finish``."""
    spinner = Spinner(node)
    _spinners.append(spinner)
    return spinner


def finish(node, status=0):
    """Ends the executor threads, the node and rclpy, once the node's own stop is done; if that takes more
    than ``TEARDOWN_DEADLINE`` wall s, the process exits with ``status`` (the one it was to end with)."""
    exit_watchdog.bound_teardown(TEARDOWN_DEADLINE, status)
    while _spinners:
        _spinners.pop().stop()
    try:
        node.destroy_node()
    finally:
        rclpy.try_shutdown()


def use_sim_time(node):
    return bool(node.get_parameter('use_sim_time').value)


def stamp(ns):
    sec, nanosec = divmod(int(ns), 1000000000)
    return Time(sec=sec, nanosec=nanosec)


def nanoseconds(time_msg):
    return time_msg.sec * 1000000000 + time_msg.nanosec


def use_realtime(node, priority):
    """Every thread of this node so far on SCHED_RR at ``priority``, said in one line; without the right to
    it one warning, and the node runs normally scheduled (as ``ros1.node.use_realtime``)."""
    try:
        count = use_round_robin(priority)
    except OSError as error:
        node.get_logger().warn('realtime_priority %d not applied (%s: needs CAP_SYS_NICE or an rtprio limit); '
                               'normal scheduling' % (priority, error.strerror))
        return
    policy, got = policy_of()
    node.get_logger().info('%d threads on %s priority %d' % (count, policy, got))


class RclpyLog(object):
    """A simulation's ``log`` (``info(text)``, ``warn(text)``) on a node's logger."""

    def __init__(self, node):
        logger = node.get_logger()
        self.info, self.warn = logger.info, logger.warning
