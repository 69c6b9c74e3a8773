"""The servo simulator on ROS 2 (rclpy node ``servo_sim``): the same simulation as the rospy node
(``servo.simulation``: PyBullet servo, encoder model, command watchdog, both command modes), with the same
topics and parameters.

Subscribes ``/motor/servo`` (std_msgs/Float64: target angle in position mode, target speed in velocity
mode). Publishes ``/sensor/encoder/servo`` (sensor_msgs/JointState, header.stamp = when the reading was
sampled) at ``encoder_rate``, and with ``use_sim_time`` true ``/clock`` at ``clock_rate``, paced by
``real_time_factor`` (see ``ros2.simulator`` for what ``use_sim_time`` means for the node that makes the
clock)::

    python -m tutorial_controller.ros2.servo.sim_node --ros-args -p use_sim_time:=true -p command_mode:=position

:ROS Parameters:
    ``servo.simulation.PARAMS``, declared with their ranges (``ros2.params``). The list that follows here (see
    ``pydoc``) is appended from those specs, so that it cannot drift from them: each name, its default and
    its meaning with the unit.
    ``use_sim_time`` (bool, false): ROS 2's own switch (see above).
"""
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from tutorial_controller import joint_state
from tutorial_controller.params import documented
from tutorial_controller.ros2 import qos
from tutorial_controller.ros2.node import stamp
from tutorial_controller.ros2.simulator import ClockPublisher, RclpyLog, run_simulator
from tutorial_controller.servo.simulation import PARAMS, ServoSimulation


if __doc__:   # absent under python -OO
    __doc__ += documented(PARAMS)


class Ros2ServoSim(object):
    def __init__(self, node, cfg, use_sim_time):
        self.node = node
        self.sim = ServoSimulation(cfg, use_sim_time, RclpyLog(node), sim_time_switch='use_sim_time')
        self.joint_name = self.sim.plant.joint_name
        self.encoder_pub = node.create_publisher(JointState, '/sensor/encoder/servo', qos.readings())
        self.clock_pub = ClockPublisher(node) if use_sim_time else None
        self.command_sub = node.create_subscription(Float64, '/motor/servo', self._on_command, qos.commands())

    def _on_command(self, msg):
        self.sim.hand_over(msg.data)

    def publish_encoder(self, stamp_ns, position, velocity):
        self.encoder_pub.publish(joint_state.fill(JointState(), stamp(stamp_ns), [self.joint_name],
                                                  [position], [velocity]))

    def run(self, running):
        clock = self.node.get_clock()
        self.sim.run(running, self.clock_pub.publish if self.clock_pub else None,
                     self.publish_encoder, lambda: clock.now().nanoseconds)

    def close(self):
        self.sim.close()


def main(argv=None):
    run_simulator('servo_sim', PARAMS, Ros2ServoSim, argv)


if __name__ == '__main__':
    main()
