"""AIR-2's messages filled field by field (no rospy, no rclpy): rospy's and rclpy's message classes have
the same field names, so each function takes a message of either and fills it; the stamp is the
middleware's own time type, made by the caller. ``SimOutputs`` publishes the simulator's readings through
either middleware's publishers.
"""
import math

from tutorial_controller import joint_state as joint_state_writer
from tutorial_controller.air2.kinematics import JOINT_NAMES


def covariance(std):
    """A 3x3 diagonal covariance, row-major, as sensor_msgs/Imu wants it."""
    v = std * std
    return [v, 0.0, 0.0, 0.0, v, 0.0, 0.0, 0.0, v]


def imu(msg, stamp, frame, reading, gyro_noise, accel_noise):
    """``reading``: (orientation xyzw, gyro, accel), as ``Air2Simulation.imu`` gives it."""
    orientation, gyro, accel = reading
    msg.header.stamp = stamp
    msg.header.frame_id = frame
    o = msg.orientation
    o.x, o.y, o.z, o.w = (float(v) for v in orientation)
    msg.orientation_covariance = covariance(1e-6)
    v = msg.angular_velocity
    v.x, v.y, v.z = (float(g) for g in gyro)
    msg.angular_velocity_covariance = covariance(gyro_noise)
    a = msg.linear_acceleration
    a.x, a.y, a.z = (float(g) for g in accel)
    msg.linear_acceleration_covariance = covariance(accel_noise)
    return msg


def ground_truth(msg, stamp, world_frame, base_frame, truth):
    """``truth``: (position, orientation xyzw, body linear, body angular), as ``Air2Simulation.ground_truth``."""
    position, orientation, body_linear, body_angular = truth
    msg.header.stamp = stamp
    msg.header.frame_id = world_frame
    msg.child_frame_id = base_frame
    pose = msg.pose.pose
    pose.position.x, pose.position.y, pose.position.z = (float(v) for v in position)
    pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w = (float(v) for v in orientation)
    twist = msg.twist.twist
    twist.linear.x, twist.linear.y, twist.linear.z = (float(v) for v in body_linear)
    twist.angular.x, twist.angular.y, twist.angular.z = (float(v) for v in body_angular)
    return msg


def transform_of(tf, odometry):
    """The TransformStamped ``tf`` of an Odometry's pose: header, child frame, translation, rotation."""
    tf.header = odometry.header
    tf.child_frame_id = odometry.child_frame_id
    p = odometry.pose.pose.position
    tf.transform.translation.x, tf.transform.translation.y, tf.transform.translation.z = p.x, p.y, p.z
    tf.transform.rotation = odometry.pose.pose.orientation
    return tf


def tank_marker(marker, world_frame, tank_radius):
    marker.header.frame_id = world_frame
    marker.ns, marker.id = 'tank', 0
    marker.type, marker.action = marker.SPHERE, marker.ADD
    marker.pose.orientation.w = 1.0
    marker.scale.x = marker.scale.y = marker.scale.z = 2.0 * tank_radius
    marker.color.r, marker.color.g, marker.color.b, marker.color.a = 0.85, 0.85, 0.8, 0.6
    return marker


def odometry(msg, stamp, odom_frame, base_frame, pose, velocity):
    """``pose``: a ``DeadReckoning`` (x, y, yaw); ``velocity``: (x_dot, y_dot, theta_dot) in the body frame."""
    msg.header.stamp = stamp
    msg.header.frame_id = odom_frame
    msg.child_frame_id = base_frame
    p = msg.pose.pose
    p.position.x, p.position.y = float(pose.x), float(pose.y)
    p.orientation.z, p.orientation.w = math.sin(0.5 * pose.yaw), math.cos(0.5 * pose.yaw)
    twist = msg.twist.twist
    twist.linear.x, twist.linear.y, twist.angular.z = (float(v) for v in velocity)
    return msg


class SimOutputs(object):
    """What ``Air2Simulation.run`` publishes, on either middleware: ``classes`` maps 'JointState', 'Imu',
    'Odometry', 'TransformStamped', 'TFMessage' and 'Marker' to that middleware's message classes;
    ``publishers`` maps 'joint_states', 'imu', 'ground_truth', 'tf' (None: no TF) and 'marker' to its
    publishers; ``stamp(ns)`` makes its time type."""

    def __init__(self, sim, classes, publishers, stamp):
        self.sim, self.cfg, self.classes, self.publishers, self.stamp = sim, sim.cfg, classes, publishers, stamp

    def scheduled(self):
        """The ``outputs`` argument of ``Air2Simulation.run``."""
        return {'joint_state': self.joint_states, 'imu': self.imu, 'ground_truth': self.ground_truth}

    def joint_states(self, ns):
        self.publishers['joint_states'].publish(joint_state_writer.fill(
            self.classes['JointState'](), self.stamp(ns), JOINT_NAMES, *self.sim.plant.joint_states()))

    def imu(self, ns):
        cfg = self.cfg
        self.publishers['imu'].publish(imu(self.classes['Imu'](), self.stamp(ns), cfg['base_frame'], self.sim.imu(),
                                           cfg['imu_gyro_noise'], cfg['imu_accel_noise']))

    def ground_truth(self, ns):
        msg = ground_truth(self.classes['Odometry'](), self.stamp(ns), self.cfg['world_frame'],
                           self.cfg['base_frame'], self.sim.ground_truth())
        self.publishers['ground_truth'].publish(msg)
        if self.publishers['tf'] is not None:
            tf = transform_of(self.classes['TransformStamped'](), msg)
            self.publishers['tf'].publish(self.classes['TFMessage'](transforms=[tf]))

    def tank_marker(self):
        self.publishers['marker'].publish(tank_marker(self.classes['Marker'](), self.cfg['world_frame'],
                                                      self.cfg['tank_radius']))
