"""AIR-2's wheel odometry on ROS 2 (rclpy node ``air2_odometry``): the same odometry as the rospy node
(``air2.odometry``), with the same relative topics and parameters; start it in the robot's namespace:

    python -m tutorial_controller.ros2.air2.odometry_node --ros-args -r __ns:=/air2 -p use_sim_time:=true

Subscribes ``joint_states``; publishes ``odom`` (nav_msgs/Odometry), one per reading and with its stamp,
and ``/tf`` odom -> base_link when ``publish_tf`` (needs tf2_msgs: see ``ros2.air2.sim_node``). The readings
are handled in the executor's thread as they come (a reading queue of 1000, as on ROS 1).

:ROS Parameters:
    ``air2.odometry.PARAMS``, declared with their ranges (``ros2.params``). The list that follows here (see
    ``pydoc``) is appended from those specs, so that it cannot drift from them: each name, its default and
    its meaning with the unit.
    ``use_sim_time`` (bool, false): ROS 2's own switch (true: the readings' stamps are sim time).
"""
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState

from tutorial_controller.air2 import messages
from tutorial_controller.air2.odometry import PARAMS, WheelOdometry
from tutorial_controller.params import ParamError, documented
from tutorial_controller.ros2 import qos
from tutorial_controller.ros2.air2.sim_node import tf_publisher
from tutorial_controller.ros2.node import bad_parameter, exit_now, finish, nanoseconds, spin_until_stopped, start
from tutorial_controller.ros2.params import declare
from tutorial_controller.sim.throttle import WallThrottle


if __doc__:   # absent under python -OO
    __doc__ += documented(PARAMS)


class Ros2Air2Odometry(object):
    def __init__(self, node, cfg):
        self.node, self.cfg = node, cfg
        logger = node.get_logger()
        unreadable, gap = WallThrottle(5.0), WallThrottle(5.0)
        self.odometry = WheelOdometry(cfg, lambda text: unreadable() and logger.warning(text),
                                      lambda text: gap() and logger.warning(text))
        self.tf_pub, self.tf_message = tf_publisher(node, '/tf') if cfg['publish_tf'] else (None, None)
        self.odom_pub = node.create_publisher(Odometry, 'odom', qos.readings())
        self.sub = node.create_subscription(JointState, 'joint_states', self._on_joint_states, qos.sensor_in(1000))

    def _on_joint_states(self, msg):
        velocity = self.odometry.update(nanoseconds(msg.header.stamp), msg.name, msg.position, msg.velocity)
        if velocity is None:
            return
        odom = messages.odometry(Odometry(), msg.header.stamp, self.cfg['odom_frame'], self.cfg['base_frame'],
                                 self.odometry.pose, velocity)
        self.odom_pub.publish(odom)
        if self.tf_pub is not None:
            self.tf_pub.publish(self.tf_message(transforms=[messages.transform_of(TransformStamped(), odom)]))


def main(argv=None):
    node = start('air2_odometry', argv)
    try:
        Ros2Air2Odometry(node, declare(node, PARAMS))
    except ParamError as e:
        bad_parameter(node, e)
    try:
        spin_until_stopped(node)
    finally:
        finish(node)
    exit_now()


if __name__ == '__main__':
    main()
