"""What the AIR-2 simulator rostests share: a probe in the robot's namespace that records the simulator's
and the odometry's topics (stamped with sim time) and commands the eight actuators. Deadlines are
wall-clock (the test's own patience); the data carries ROS time.
"""
import math
import threading
import time

import numpy as np
import rospy
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64

from rostest_support import wait_until
from tutorial_controller.air2.kinematics import WHEELS


def rotation(q):
    """Rotation matrix of a quaternion (x, y, z, w)."""
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def yaw_between(q0, q1):
    """Turn (rad) about the body's z axis from orientation q0 to q1."""
    relative = rotation(q0).T @ rotation(q1)
    return math.atan2(relative[1, 0], relative[0, 0])


class Air2Probe(object):
    def __init__(self):
        self.lock = threading.Lock()
        self.truth = []     # (t, position xyz, twist [vx, vy, vz, wx, wy, wz], quaternion xyzw)
        self.odom = []      # (t, pose [x, y, yaw], twist [x_dot, y_dot, theta_dot])
        self.imu = []       # (t, gyro xyz, accel xyz, gyro variance, accel variance)
        self.joints = []    # (t, names, positions, velocities)
        rospy.Subscriber('ground_truth/odom', Odometry, self._on_truth, queue_size=10000, tcp_nodelay=True)
        rospy.Subscriber('odom', Odometry, self._on_odom, queue_size=10000, tcp_nodelay=True)
        rospy.Subscriber('imu', Imu, self._on_imu, queue_size=10000, tcp_nodelay=True)
        rospy.Subscriber('joint_states', JointState, self._on_joints, queue_size=10000, tcp_nodelay=True)
        self.wheel_pubs = [rospy.Publisher('%s_wheel/command' % w, Float64, queue_size=10) for w in WHEELS]
        self.steer_pubs = [rospy.Publisher('%s_steer/command' % w, Float64, queue_size=10) for w in WHEELS]

    # --- recording ----------------------------------------------------------------------------------
    def _on_truth(self, msg):
        p, v, w = msg.pose.pose.position, msg.twist.twist.linear, msg.twist.twist.angular
        q = msg.pose.pose.orientation
        with self.lock:
            self.truth.append((msg.header.stamp.to_sec(), np.array([p.x, p.y, p.z]),
                               np.array([v.x, v.y, v.z, w.x, w.y, w.z]), np.array([q.x, q.y, q.z, q.w])))

    def _on_odom(self, msg):
        p, q, v, w = msg.pose.pose.position, msg.pose.pose.orientation, msg.twist.twist.linear, msg.twist.twist.angular
        yaw = 2.0 * math.atan2(q.z, q.w)
        with self.lock:
            self.odom.append((msg.header.stamp.to_sec(), np.array([p.x, p.y, yaw]), np.array([v.x, v.y, w.z])))

    def _on_imu(self, msg):
        g, a = msg.angular_velocity, msg.linear_acceleration
        with self.lock:
            self.imu.append((msg.header.stamp.to_sec(), np.array([g.x, g.y, g.z]), np.array([a.x, a.y, a.z]),
                             msg.angular_velocity_covariance[0], msg.linear_acceleration_covariance[0]))

    def _on_joints(self, msg):
        with self.lock:
            self.joints.append((msg.header.stamp.to_sec(), list(msg.name), np.array(msg.position),
                                np.array(msg.velocity)))

    def between(self, series, start, end):
        with self.lock:
            return [s for s in getattr(self, series) if start <= s[0] <= end]

    def nearest(self, series, t):
        """The sample of ``series`` stamped nearest to ``t`` (None when there is none)."""
        with self.lock:
            data = getattr(self, series)
            return min(data, key=lambda s: abs(s[0] - t)) if data else None

    def latest(self, series):
        with self.lock:
            data = getattr(self, series)
            return data[-1] if data else None

    def sim_time(self):
        last = self.latest('truth')
        return -1.0 if last is None else last[0]

    # --- waiting and commanding ---------------------------------------------------------------------
    def wait_for_topics(self, timeout=30.0, series=('truth', 'odom', 'imu', 'joints')):
        return wait_until(lambda: all(self.latest(s) is not None for s in series), timeout)

    def wait_sim_time(self, t, timeout):
        """True once ground truth stamped >= t (sim s) has arrived."""
        return wait_until(lambda: self.sim_time() >= t, timeout)

    def publish(self, steering=None, speeds=None):
        for pubs, values in ((self.steer_pubs, steering), (self.wheel_pubs, speeds)):
            if values is not None:
                for pub, value in zip(pubs, values):
                    pub.publish(Float64(float(value)))

    def hold_command(self, steering, speeds, duration, timeout, period=0.1):
        """Publishes the command every ``period`` sim s for ``duration`` sim s (the simulator stops
        wheels whose command goes stale); returns the sim times (start, end) or None on a wall timeout."""
        start = self.sim_time()
        end = start + duration
        next_t = start
        deadline = time.monotonic() + timeout
        while self.sim_time() < end:
            if time.monotonic() > deadline or rospy.is_shutdown():
                return None
            self.publish(steering, speeds)
            next_t += period
            if not wait_until(lambda: self.sim_time() >= min(next_t, end), deadline - time.monotonic()):
                return None
        return start, end

    def joint(self, sample, name):
        """(position, velocity) of the named joint in a joint_states sample."""
        i = sample[1].index(name)
        return sample[2][i], sample[3][i]
