"""The AIR-2 odometry node (``air2_odometry``): body velocity from the wheel encoders.

Each ``joint_states`` message (the simulator's encoders) gives the four steering angles and wheel speeds;
the cross layout's forward kinematics (``kinematics.CrossKinematics.forward``, the closed-form least
squares) turns them into the body velocity, published as odometry. Topic names are relative (the launch
file pushes the robot's namespace).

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
    ``~transport_tuning`` (true): rospy transport tuning (``ros.tuning``); false: public API only.
"""
import math

from tutorial_controller import params as P
from tutorial_controller.air2.dead_reckoning import DeadReckoning
from tutorial_controller.air2.kinematics import (GEOMETRY_PARAMS, STEER_JOINTS, WHEEL_JOINTS,
                                                 CrossKinematics)
from tutorial_controller.joint_state import JointStateReader
from tutorial_controller.ros.node import read_private, run_node
from tutorial_controller.ros.tuning import SIMULATOR_STALL_GUARD, TUNING_PARAM, Tuning, publisher


PARAMS = GEOMETRY_PARAMS + [
    P.Param('odom_frame', 'odom', str, None, 'frame of the dead-reckoned pose'),
    P.Param('base_frame', 'base_link', str, None, 'the body frame'),
    P.Param('publish_tf', False, bool, None, 'broadcast odom -> base_link'),
    P.Param('max_gap', 0.5, float, P.positive, 'longest gap between readings that is integrated, s'),
    TUNING_PARAM,
]


class EncoderReader(object):
    """The steering angles and wheel speeds, in wheel order, out of a JointState's arrays (the package's
    one ``joint_state.JointStateReader``)."""

    def __init__(self):
        self._reader = JointStateReader(STEER_JOINTS + WHEEL_JOINTS)

    def read(self, names, positions, velocities):
        """(steering, speeds) lists, or raises ValueError (JointStateError) saying what is wrong."""
        joints = self._reader.read(names, position=positions, velocity=velocities)
        steers = len(STEER_JOINTS)
        return joints['position'][:steers], joints['velocity'][steers:]


class Air2Odometry(object):
    def __init__(self, cfg):
        import rospy
        from nav_msgs.msg import Odometry
        from sensor_msgs.msg import JointState
        self._rospy, self._Odometry = rospy, Odometry
        self.cfg = cfg
        self.tuning = Tuning(cfg['transport_tuning'])
        self.kinematics = CrossKinematics(cfg['half_span'], cfg['wheel_radius'])
        self.reader = EncoderReader()
        self.pose = DeadReckoning()
        self._last_stamp = None
        self._integrated = 0   # readings integrated so far (a gap before the first is the start-up)
        # Every reading is integrated and published, also after the node lost the CPU for a while: written
        # from the callback (no writer thread that can fall behind and drop), never blocking on a stalled
        # subscriber (the simulators' guard), and a receive queue of 1000 readings (2 wall s at 10x real
        # time; rospy keeps only the last ``queue_size`` of what one read brings: with 100, stopped for
        # 0.5 wall s at 10x, 99 of 230 readings were lost)
        self.tf_pub = None
        if cfg['publish_tf']:
            from tf2_msgs.msg import TFMessage
            self._TFMessage = TFMessage
            self.tf_pub = publisher(self.tuning, '/tf', TFMessage, SIMULATOR_STALL_GUARD)
        self.odom_pub = publisher(self.tuning, 'odom', Odometry, SIMULATOR_STALL_GUARD)
        self.sub = rospy.Subscriber('joint_states', JointState, self._on_joint_states, queue_size=1000,
                                    tcp_nodelay=True)

    def _on_joint_states(self, msg):
        rospy = self._rospy
        try:
            steering, speeds = self.reader.read(msg.name, msg.position, msg.velocity)
        except ValueError as e:
            rospy.logwarn_throttle(5.0, 'air2_odometry: ignored a reading: %s' % e)
            return
        x_dot, y_dot, theta_dot = self.kinematics.forward(steering, speeds)
        stamp = msg.header.stamp
        if self._last_stamp is not None:
            dt = (stamp - self._last_stamp).to_sec()
            if 0.0 < dt <= self.cfg['max_gap']:
                self.pose.update(x_dot, y_dot, theta_dot, dt)
                self._integrated += 1
            elif dt != 0.0 and self._integrated:
                rospy.logwarn_throttle(5.0, 'air2_odometry: %.3f s between readings: not integrated' % dt)
        self._last_stamp = stamp
        self.publish(stamp, x_dot, y_dot, theta_dot)

    def publish(self, stamp, x_dot, y_dot, theta_dot):
        msg = self._Odometry()
        msg.header.stamp = stamp
        msg.header.frame_id = self.cfg['odom_frame']
        msg.child_frame_id = self.cfg['base_frame']
        pose = msg.pose.pose
        pose.position.x, pose.position.y = self.pose.x, self.pose.y
        pose.orientation.z, pose.orientation.w = math.sin(0.5 * self.pose.yaw), math.cos(0.5 * self.pose.yaw)
        twist = msg.twist.twist
        twist.linear.x, twist.linear.y, twist.angular.z = x_dot, y_dot, theta_dot
        self.odom_pub.publish(msg)
        if self.tf_pub is not None:
            from geometry_msgs.msg import TransformStamped
            tf = TransformStamped()
            tf.header = msg.header
            tf.child_frame_id = msg.child_frame_id
            tf.transform.translation.x, tf.transform.translation.y = self.pose.x, self.pose.y
            tf.transform.rotation = pose.orientation
            self.tf_pub.publish(self._TFMessage(transforms=[tf]))


def main(argv=None):
    return run_node('air2_odometry', lambda: Air2Odometry(read_private(PARAMS)), argv)


if __name__ == '__main__':
    main()
