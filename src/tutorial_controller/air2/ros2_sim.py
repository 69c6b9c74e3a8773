"""The AIR-2 simulator on ROS 2 (rclpy node ``air2_sim``): the same simulation as the rospy node
(``air2.simulation``), with the same relative topics and parameters; start it in the robot's namespace:

    python -m tutorial_controller.air2.ros2_sim --ros-args -r __ns:=/air2 -p use_sim_time:=true

Subscribes ``<wheel>_wheel/command`` and ``<wheel>_steer/command`` (std_msgs/Float64). Publishes
``joint_states``, ``imu``, ``ground_truth/odom``, ``tank_marker`` (transient local, as ROS 1's latch) and,
with ``use_sim_time`` true, ``/clock`` (see ``ros2.simulator``). ``/tf`` (``publish_tf``) needs
tf2_msgs, which has no wheel on PyPI: without it the node says so once and publishes the rest.
"""
from tutorial_controller.air2 import messages
from tutorial_controller.air2.kinematics import STEER_COMMAND, WHEEL_COMMAND, WHEELS
from tutorial_controller.air2.simulation import GROUND_TRUTH_TOPIC, PARAMS, TANK_MARKER_TOPIC, Air2Simulation
from tutorial_controller.ros2 import qos
from tutorial_controller.ros2.node import stamp
from tutorial_controller.ros2.simulator import ClockPublisher, RclpyLog, run_simulator


def tf_publisher(node, topic):
    """A /tf publisher (tf2_msgs/TFMessage) and its message class, or (None, None) with one warning when
    tf2_msgs is not installed."""
    try:
        from tf2_msgs.msg import TFMessage
    except ImportError:
        node.get_logger().warning('publish_tf: tf2_msgs is not installed (no wheel on PyPI): no %s' % topic)
        return None, None
    return node.create_publisher(TFMessage, topic, qos.readings()), TFMessage


class Ros2Air2Sim(object):
    def __init__(self, node, cfg, use_sim_time):
        from geometry_msgs.msg import TransformStamped
        from nav_msgs.msg import Odometry
        from sensor_msgs.msg import Imu, JointState
        from std_msgs.msg import Float64
        from visualization_msgs.msg import Marker
        self.node, self.cfg = node, cfg
        self._msgs = dict(Imu=Imu, JointState=JointState, Odometry=Odometry, TransformStamped=TransformStamped,
                          Marker=Marker)
        self.sim = Air2Simulation(cfg, use_sim_time, RclpyLog(node), sim_time_switch='use_sim_time')
        self.plant = self.sim.plant
        readings = qos.readings()
        self.joint_pub = node.create_publisher(JointState, 'joint_states', readings)
        self.imu_pub = node.create_publisher(Imu, 'imu', readings)
        self.truth_pub = node.create_publisher(Odometry, GROUND_TRUTH_TOPIC, readings)
        self.tf_pub, self._TFMessage = tf_publisher(node, '/tf') if cfg['publish_tf'] else (None, None)
        self.marker_pub = node.create_publisher(Marker, TANK_MARKER_TOPIC, qos.latched())
        self.clock_pub = ClockPublisher(node) if use_sim_time else None
        self.subscribers = [
            node.create_subscription(Float64, pattern % wheel, self._command_callback((kind, i)), qos.commands())
            for i, wheel in enumerate(WHEELS) for kind, pattern in (('wheel', WHEEL_COMMAND), ('steer', STEER_COMMAND))]

    def _command_callback(self, key):
        return lambda msg: self.sim.hand_over(key, msg.data)

    def publish_joint_states(self, ns):
        positions, velocities = self.plant.joint_states()
        self.joint_pub.publish(messages.joint_state(self._msgs['JointState'](), stamp(ns),
                                                    [float(p) for p in positions], [float(v) for v in velocities]))

    def publish_imu(self, ns):
        cfg = self.cfg
        self.imu_pub.publish(messages.imu(self._msgs['Imu'](), stamp(ns), cfg['base_frame'], self.sim.imu(),
                                          cfg['imu_gyro_noise'], cfg['imu_accel_noise']))

    def publish_ground_truth(self, ns):
        msg = messages.ground_truth(self._msgs['Odometry'](), stamp(ns), self.cfg['world_frame'],
                                    self.cfg['base_frame'], self.sim.ground_truth())
        self.truth_pub.publish(msg)
        if self.tf_pub is not None:
            tf = messages.transform_of(self._msgs['TransformStamped'](), msg)
            self.tf_pub.publish(self._TFMessage(transforms=[tf]))

    def publish_tank_marker(self):
        self.marker_pub.publish(messages.tank_marker(self._msgs['Marker'](), self.cfg['world_frame'],
                                                     self.cfg['tank_radius']))

    def run(self, running):
        clock = self.node.get_clock()
        self.sim.run(running, self.clock_pub.publish if self.clock_pub else None, self.publish_tank_marker,
                     {'joint_state': self.publish_joint_states, 'imu': self.publish_imu,
                      'ground_truth': self.publish_ground_truth},
                     lambda: clock.now().nanoseconds)

    def close(self):
        self.sim.close()


def main(argv=None):
    run_simulator('air2_sim', PARAMS, Ros2Air2Sim, argv)


if __name__ == '__main__':
    main()
