"""What the two simulator nodes share on the ROS side: their ``main()`` (``run_simulator``), exact stamps
from integer nanoseconds (``stamp``) and the simulations' ``log`` on rospy (``RospyLog``).
"""
import sys

import rospy

from tutorial_controller import params
from tutorial_controller.control.log_lines import LineWriter
from tutorial_controller.ros1.node import bad_parameter, freeze_set_up, init_node, read_private, use_realtime


SHUTDOWN_LOG_S = 0.5    # wall s a stopping simulator waits for its last lines (its summary among them)


class RospyLog(object):
    """A simulation's ``log`` (``info(text)``, ``warn(text)``) on rospy, written by a thread of its own: a
    terminal that does not read (``output="screen"``, Ctrl-S) must not stop the simulation's loop and its
    /clock. ``flush(timeout)`` waits (wall s) for the lines still to be written."""

    def __init__(self, rospy):
        self._lines = LineWriter('simulation log')
        self._lines.start()

    def info(self, text):
        self._lines.put(rospy.loginfo, text)

    def warn(self, text):
        self._lines.put(rospy.logwarn, text)

    def flush(self, timeout=SHUTDOWN_LOG_S):
        return self._lines.flush(timeout)


def stamp(ns):
    secs, nsecs = divmod(int(ns), 1000000000)
    return rospy.Time(secs, nsecs)


def run_simulator(node_name, param_specs, sim_class, argv=None):
    """The ``main()`` of a simulator node: init, read and validate its params (nonsense: one fatal line and
    exit ``node.BAD_PARAMETER_EXIT``), build ``sim_class(cfg, use_sim_time)``, put its threads on SCHED_RR if
    ``~realtime_priority`` says so (a simulator stands in for hardware, which a busy controller machine
    does not slow down), run it until shutdown, close it."""
    import pybullet  # after init: it prints a line as it loads
    init_node(node_name, argv=argv if argv is not None else sys.argv)
    try:
        cfg = read_private(param_specs)
    except params.ParamError as e:
        bad_parameter(e)
    use_sim_time = bool(rospy.get_param('/use_sim_time', False))
    try:
        sim = sim_class(cfg, use_sim_time)
    except (ValueError, RuntimeError) as e:
        bad_parameter(e)
    if cfg['realtime_priority']:
        use_realtime(cfg['realtime_priority'])
    freeze_set_up()
    try:
        sim.run()
    except rospy.ROSInterruptException:
        pass
    except rospy.ROSException:
        if not rospy.is_shutdown():
            raise
        # shut down mid-publish: the topic closed under the loop ("publish() to a closed topic")
    except pybullet.error as e:     # the physics server went away: the GUI window was closed, typically
        rospy.logfatal('%s: PyBullet stopped: %s', node_name, e)
        sys.exit(1)
    finally:
        sim.close()
