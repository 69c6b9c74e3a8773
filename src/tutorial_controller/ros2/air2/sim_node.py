"""The AIR-2 simulator on ROS 2 (rclpy node ``air2_sim``): the same simulation as the rospy node
(``air2.simulation``), with the same relative topics and parameters; start it in the robot's namespace:

    python -m tutorial_controller.ros2.air2.sim_node --ros-args -r __ns:=/air2 -p use_sim_time:=true

Subscribes ``<wheel>_wheel/command`` and ``<wheel>_steer/command`` (std_msgs/Float64). Publishes
``joint_states``, ``imu``, ``ground_truth/odom``, ``tank_marker`` (transient local, as ROS 1's latch) and,
with ``use_sim_time`` true, ``/clock`` (see ``ros2.simulator``). ``/tf`` (``publish_tf``) needs
tf2_msgs, which has no wheel on PyPI: without it the node says so once and publishes the rest.

:ROS Parameters:
    ``air2.simulation.PARAMS``, declared with their ranges (``ros2.params``). The list that follows here (see
    ``pydoc``) is appended from those specs, so that it cannot drift from them: each name, its default and
    its meaning with the unit.
    ``use_sim_time`` (bool, false): ROS 2's own switch (see above).
"""
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64
from visualization_msgs.msg import Marker

from tutorial_controller.air2 import messages
from tutorial_controller.air2.kinematics import STEER_COMMAND, WHEEL_COMMAND, WHEELS
from tutorial_controller.air2.simulation import GROUND_TRUTH_TOPIC, PARAMS, TANK_MARKER_TOPIC, Air2Simulation
from tutorial_controller.params import documented
from tutorial_controller.ros2 import qos
from tutorial_controller.ros2.node import stamp
from tutorial_controller.ros2.simulator import ClockPublisher, RclpyLog, run_simulator


if __doc__:   # absent under python -OO
    __doc__ += documented(PARAMS)


try:   # no wheel on PyPI: without it the nodes publish no /tf
    from tf2_msgs.msg import TFMessage
except ImportError:
    TFMessage = None


def tf_publisher(node, topic):
    """A /tf publisher (tf2_msgs/TFMessage) and its message class, or (None, None) with one warning when
    tf2_msgs is not installed."""
    if TFMessage is None:
        node.get_logger().warning('publish_tf: tf2_msgs is not installed (no wheel on PyPI): no %s' % topic)
        return None, None
    return node.create_publisher(TFMessage, topic, qos.readings()), TFMessage


class Ros2Air2Sim(object):
    def __init__(self, node, cfg, use_sim_time):
        self.node, self.cfg = node, cfg
        self.sim = Air2Simulation(cfg, use_sim_time, RclpyLog(node), sim_time_switch='use_sim_time')
        readings = qos.readings()
        tf, TFMessage = tf_publisher(node, '/tf') if cfg['publish_tf'] else (None, None)
        self.outputs = messages.SimOutputs(self.sim, dict(
            JointState=JointState, Imu=Imu, Odometry=Odometry, TransformStamped=TransformStamped,
            TFMessage=TFMessage, Marker=Marker), dict(
            joint_states=node.create_publisher(JointState, 'joint_states', readings),
            imu=node.create_publisher(Imu, 'imu', readings),
            ground_truth=node.create_publisher(Odometry, GROUND_TRUTH_TOPIC, readings),
            tf=tf, marker=node.create_publisher(Marker, TANK_MARKER_TOPIC, qos.latched())), stamp)
        self.clock_pub = ClockPublisher(node) if use_sim_time else None
        self.subscribers = [
            node.create_subscription(Float64, pattern % wheel, self._command_callback((kind, i)), qos.commands())
            for i, wheel in enumerate(WHEELS) for kind, pattern in (('wheel', WHEEL_COMMAND), ('steer', STEER_COMMAND))]

    def _command_callback(self, key):
        return lambda msg: self.sim.hand_over(key, msg.data)

    def run(self, running):
        clock = self.node.get_clock()
        self.sim.run(running, self.clock_pub.publish if self.clock_pub else None, self.outputs.tank_marker,
                     self.outputs.scheduled(), lambda: clock.now().nanoseconds)

    def close(self):
        self.sim.close()


def main(argv=None):
    run_simulator('air2_sim', PARAMS, Ros2Air2Sim, argv)


if __name__ == '__main__':
    main()
