"""What the simulator nodes share on rclpy (as ``ros1.simulator`` on rospy): their ``main()``
(``run_simulator``) and the /clock publisher (``ClockPublisher``).

The simulator's own ``use_sim_time``, read at start, switches the simulation to sim time (pace by
``real_time_factor``, publish /clock, stamp with the simulated time), as ``/use_sim_time`` does on ROS 1.
It is then set back to false on the node itself: the node that makes /clock need not receive it (rclpy's
time source would subscribe it, at 1 kHz and more, on the node's executor thread); the node's messages
carry the simulated time all the same.
"""
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock

from tutorial_controller import params
from tutorial_controller.ros2 import qos
from tutorial_controller.ros2.node import (RclpyLog, bad_parameter, exit_now, finish, running, spin_in_background,
                                           start, use_realtime, use_sim_time)
from tutorial_controller.ros2.params import declare


class ClockPublisher(object):
    """/clock (rosgraph_msgs/Clock) from integer nanoseconds, one message updated in place."""

    def __init__(self, node):
        self._msg = Clock()
        self._publisher = node.create_publisher(Clock, '/clock', qos.readings())

    def publish(self, ns):
        t = self._msg.clock
        t.sec, t.nanosec = divmod(ns, 1000000000)
        self._publisher.publish(self._msg)


def run_simulator(node_name, param_specs, sim_class, argv=None):
    """The ``main()`` of a simulator node on rclpy: start, declare and validate its parameters (nonsense:
    one FATAL line and exit ``params.BAD_PARAMETER_EXIT``), build ``sim_class(node, cfg, use_sim_time)``,
    SCHED_RR if ``realtime_priority`` says so, its callbacks on a thread of their own, run it in the main
    thread until a stop signal (``sim.run(running)``), close it."""
    node = start(node_name, argv)
    try:
        cfg = declare(node, param_specs)
    except params.ParamError as e:
        bad_parameter(node, e)
    import pybullet  # after the parameters: it prints a line as it loads, and a bad parameter says one
    sim_time = use_sim_time(node)
    if sim_time:
        node.set_parameters([Parameter('use_sim_time', value=False)])
    try:
        sim = sim_class(node, cfg, sim_time)
    except (ValueError, RuntimeError) as e:
        bad_parameter(node, e)
    if cfg['realtime_priority']:
        use_realtime(node, cfg['realtime_priority'])
    spin_in_background(node)
    status = 0
    try:
        sim.run(running(node))
    except pybullet.error as e:     # the physics server went away: the GUI window was closed, typically
        node.get_logger().fatal('PyBullet stopped: %s' % e)
        status = 1
    except Exception:
        if node.context.ok():
            raise
        # shut down mid-publish: the context went under the loop
    finally:
        sim.close()
        finish(node, status)
    exit_now(status)


__all__ = ['ClockPublisher', 'RclpyLog', 'run_simulator']
