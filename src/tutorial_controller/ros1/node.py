"""Node start-up, the same for every node of the package: private parameters read once and validated
(``read_private``), one answer to nonsense (``bad_parameter``): one FATAL line naming the parameter,
then exit status ``BAD_PARAMETER_EXIT``; and a bounded stop (``init_node``: SIGINT/SIGTERM end the
node within a second). ``run_node`` is a node's whole main().
"""
import gc
import sys

import rospy

from tutorial_controller.control.realtime import policy_of, use_round_robin
from tutorial_controller.params import BAD_PARAMETER_EXIT, validate
from tutorial_controller.process import exit_watchdog


def read_private(specs):
    """Reads every spec from the node's private namespace (``~name``) once and validates it."""
    raw = {spec.name: rospy.get_param('~' + spec.name, spec.default) for spec in specs}
    return validate(specs, raw)


def bad_parameter(error):
    """Ends the node for a parameter it cannot run with (``error``: a ParamError or ValueError)."""
    rospy.logfatal('%s: bad parameter: %s', rospy.get_name(), error)
    sys.exit(BAD_PARAMETER_EXIT)


SHUTDOWN_DEADLINE = 1.0   # wall s from SIGINT/SIGTERM to the exit, at the latest (the promise is 2 s)


def init_node(name, **kwargs):
    """``rospy.init_node`` for the package's nodes, with a bounded stop (``bound_shutdown``)."""
    rospy.init_node(name, **kwargs)
    bound_shutdown()


def bound_shutdown(deadline=SHUTDOWN_DEADLINE):
    """SIGINT and SIGTERM end the node within ``deadline`` wall seconds, whatever it is doing.

    rospy's own handler only sets its shutdown flag and runs its hooks: a thread stuck in a socket write
    to a peer across a cut link, or rospy unregistering from a master it cannot reach, kept a node alive
    until roslaunch's SIGKILL (15 s after SIGINT). This handler, chained in front of rospy's, starts a
    watchdog thread on the wall clock; if the node has not exited by the deadline, it names what the main
    thread is stuck in on stderr and exits at once with status 1. A clean stop never waits for it."""
    exit_watchdog.bound_on_signals(deadline)


def use_realtime(priority):
    """Every thread of this node so far on SCHED_RR at ``priority`` (threads started later inherit it),
    said in one line; without the right to it one warning, and the node runs normally scheduled."""
    try:
        count = use_round_robin(priority)
    except OSError as error:
        rospy.logwarn('%s: ~realtime_priority %d not applied (%s: needs CAP_SYS_NICE or an rtprio limit); '
                      'normal scheduling', rospy.get_name(), priority, error.strerror)
        return
    policy, got = policy_of()
    rospy.loginfo('%s: %d threads on %s priority %d', rospy.get_name(), count, policy, got)


def freeze_set_up():
    """After a node's set-up: one full collection, then the objects that survive it (the imports: rospy,
    genpy, numpy, the message classes; about 70 thousand) leave the cyclic collector's view
    (``gc.freeze``). They are never garbage, and a full collection that walks them holds the GIL, so
    every thread of the node stops for the whole walk (the figures: docs/benchmarks.md, Goal flood)."""
    gc.collect()
    gc.freeze()


def run_node(node_name, make, argv=None):
    """A node's whole ``main()``: init, ``make()`` (reads the params and builds the node; a ValueError,
    ParamError included, is a parameter it cannot run with: ``bad_parameter``), then spin until shutdown."""
    init_node(node_name, argv=argv if argv is not None else sys.argv)
    try:
        node = make()
    except ValueError as error:
        bad_parameter(error)
    freeze_set_up()
    rospy.spin()
    return node
