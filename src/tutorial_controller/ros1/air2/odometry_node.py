"""The AIR-2 odometry node (``air2_odometry``): body velocity from the wheel encoders.

Each ``joint_states`` message (the simulator's encoders) gives the four steering angles and wheel speeds;
the cross layout's forward kinematics (``kinematics.CrossKinematics.forward``, the closed-form least
squares) turns them into the body velocity, published as odometry. Topic names are relative (the launch
file pushes the robot's namespace). The odometry itself is ``air2.odometry``, shared with the rclpy node.

:Subscribed topics:
    ``joint_states`` (sensor_msgs/JointState): must name the eight joints of ``kinematics.JOINT_NAMES``
    with positions and velocities.

:Published topics:
    ``odom`` (nav_msgs/Odometry, frame ``~odom_frame``, child ``~base_frame``), one per joint_states
    message and with its stamp: twist in the body frame (linear.x = x_dot, linear.y = y_dot,
    angular.z = theta_dot); pose by planar dead reckoning from the start (``dead_reckoning``).
    ``/tf`` odom -> base_link when ``~publish_tf`` (off by default: the simulator's ground truth owns
    base_link's parent).

:ROS Parameters:
    ``~wheel_radius`` (0.05 m), ``~half_span`` (0.18 m): the geometry (``kinematics.GEOMETRY_PARAMS``);
    ``~odom_frame`` ('odom'), ``~base_frame`` ('base_link'), ``~publish_tf`` (false),
    ``~max_gap`` (0.5 s): a gap between readings longer than this is not integrated into the pose.
    ``~transport_tuning`` (true): rospy transport tuning (``ros1.tuning``); false: public API only.
"""
import rospy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from tf2_msgs.msg import TFMessage

from tutorial_controller.air2 import messages
from tutorial_controller.air2.odometry import PARAMS as ODOMETRY_PARAMS
from tutorial_controller.air2.odometry import WheelOdometry
from tutorial_controller.ros1.node import read_private, run_node
from tutorial_controller.ros1.tuning import SIMULATOR_STALL_GUARD, TUNING_PARAM, Tuning, publisher


PARAMS = ODOMETRY_PARAMS + [TUNING_PARAM]

__all__ = ['PARAMS', 'Air2Odometry', 'main']


class Air2Odometry(object):
    def __init__(self, cfg):
        self.cfg = cfg
        self.tuning = Tuning(cfg['transport_tuning'])
        # one throttle per warning: rospy's keys a throttle on the line that calls it
        self.odometry = WheelOdometry(cfg, lambda text: rospy.logwarn_throttle(5.0, text),
                                      lambda text: rospy.logwarn_throttle(5.0, text))
        # Every reading is integrated and published, also after the node lost the CPU for a while: written
        # from the callback (no writer thread that can fall behind and drop), never blocking on a stalled
        # subscriber (the simulators' guard), and a receive queue of 1000 readings (2 wall s at 10x real
        # time; rospy keeps only the last ``queue_size`` of what one read brings, so a short queue loses
        # readings after a pause: docs/benchmarks.md, The AIR-2 simulator)
        self.tf_pub = None
        if cfg['publish_tf']:
            self.tf_pub = publisher(self.tuning, '/tf', TFMessage, SIMULATOR_STALL_GUARD)
        self.odom_pub = publisher(self.tuning, 'odom', Odometry, SIMULATOR_STALL_GUARD)
        self.sub = rospy.Subscriber('joint_states', JointState, self._on_joint_states, queue_size=1000,
                                    tcp_nodelay=True)

    def _on_joint_states(self, msg):
        stamp = msg.header.stamp
        velocity = self.odometry.update(stamp.to_nsec(), msg.name, msg.position, msg.velocity)
        if velocity is not None:
            self.publish(stamp, velocity)

    def publish(self, stamp, velocity):
        msg = messages.odometry(Odometry(), stamp, self.cfg['odom_frame'], self.cfg['base_frame'],
                                self.odometry.pose, velocity)
        self.odom_pub.publish(msg)
        if self.tf_pub is not None:
            self.tf_pub.publish(TFMessage(transforms=[messages.transform_of(TransformStamped(), msg)]))


def main(argv=None):
    return run_node('air2_odometry', lambda: Air2Odometry(read_private(PARAMS)), argv)


if __name__ == '__main__':
    main()
