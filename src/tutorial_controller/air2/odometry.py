"""AIR-2's wheel odometry without its middleware (no rospy, no rclpy): the node's parameters, the encoders
read out of a JointState's arrays, the body velocity by the cross layout's forward kinematics and the pose
by dead reckoning, shared by the rospy node (``odometry_node``) and the rclpy one (``ros2_odometry``).

``WheelOdometry(cfg, warn_unreadable, warn_gap).update(stamp_ns, names, positions, velocities)`` returns the
body velocity (x_dot, y_dot, theta_dot), after integrating it into ``pose`` over the time since the previous
reading; or None for a reading it cannot read (``warn_unreadable(text)`` said why). A gap longer than
``~max_gap`` is not integrated (``warn_gap(text)``). Two warners, so that each can be throttled alone.
"""
from tutorial_controller import params as P
from tutorial_controller.air2.dead_reckoning import DeadReckoning
from tutorial_controller.air2.kinematics import GEOMETRY_PARAMS, STEER_JOINTS, WHEEL_JOINTS, CrossKinematics
from tutorial_controller.joint_state import JointStateReader

PARAMS = GEOMETRY_PARAMS + [
    P.Param('odom_frame', 'odom', str, None, 'frame of the dead-reckoned pose'),
    P.Param('base_frame', 'base_link', str, None, 'the body frame'),
    P.Param('publish_tf', False, bool, None, 'broadcast odom -> base_link'),
    P.Param('max_gap', 0.5, float, P.positive, 'longest gap between readings that is integrated, s'),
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


class WheelOdometry(object):
    def __init__(self, cfg, warn_unreadable, warn_gap):
        self.cfg, self._warn_unreadable, self._warn_gap = cfg, warn_unreadable, warn_gap
        self.kinematics = CrossKinematics(cfg['half_span'], cfg['wheel_radius'])
        self.reader = EncoderReader()
        self.pose = DeadReckoning()
        self._last_ns = None
        self._integrated = 0   # readings integrated so far (a gap before the first is the start-up)

    def update(self, stamp_ns, names, positions, velocities):
        try:
            steering, speeds = self.reader.read(names, positions, velocities)
        except ValueError as e:
            self._warn_unreadable('air2_odometry: ignored a reading: %s' % e)
            return None
        velocity = self.kinematics.forward(steering, speeds)
        if self._last_ns is not None:
            dt = (stamp_ns - self._last_ns) * 1e-9
            if 0.0 < dt <= self.cfg['max_gap']:
                self.pose.update(*velocity, dt)
                self._integrated += 1
            elif dt != 0.0 and self._integrated:
                self._warn_gap('air2_odometry: %.3f s between readings: not integrated' % dt)
        self._last_ns = stamp_ns
        return velocity
