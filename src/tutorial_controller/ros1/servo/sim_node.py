"""The servo simulator node (``servo_sim``): a PyBullet servo standing in for the chapter's V-REP scene.

Subscribes ``/motor/servo`` (std_msgs/Float64: target angle in position mode, target speed in velocity
mode). Publishes ``/sensor/encoder/servo`` (sensor_msgs/JointState: name, position, velocity, header.stamp =
the time the reading was sampled) at ``~encoder_rate``, and with ``/use_sim_time`` true ``/clock``
(rosgraph_msgs/Clock) at ``~clock_rate``, pacing the simulation by ``~real_time_factor``. Without sim time it
runs in real time on wall time and publishes no clock. See docs/servo_sim.md for the parameters and figures.

A command older than ``~command_timeout`` (simulated seconds, counted in physics steps) is replaced by the
safe one: velocity 0, or hold the measured angle in position mode, with one warning each time (the controller
is gone or cut off; the servo must not run on into its end stop).

The simulation itself (the loop, the encoder model, the watchdog) is ``servo.simulation``, shared with the
rclpy node; this module is its rospy transport. The subscriber callback only hands the command over.

:ROS Parameters:
    The list that follows here (see ``pydoc``) is appended from the specs (``PARAMS``), so that it cannot
    drift from them: each name, its default and its meaning with the unit.
"""
import rospy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from tutorial_controller import joint_state
from tutorial_controller.params import documented
from tutorial_controller.ros1.simulator import RospyLog, run_simulator, stamp
from tutorial_controller.ros1.tuning import SIMULATOR_STALL_GUARD, TUNING_PARAM, Tuning, publisher
from tutorial_controller.ros1.tuning.clock import take_over_clock
from tutorial_controller.servo.simulation import PARAMS as SIMULATION_PARAMS
from tutorial_controller.servo.simulation import ServoSimulation


PARAMS = SIMULATION_PARAMS + [TUNING_PARAM]

if __doc__:   # absent under python -OO
    __doc__ += documented(PARAMS)


class ServoSim(object):
    def __init__(self, cfg, use_sim_time):
        self.tuning = Tuning(cfg['transport_tuning'])
        self.log = RospyLog(rospy)
        self.sim = ServoSimulation(cfg, use_sim_time, self.log)
        self.plant, self.clock = self.sim.plant, self.sim.clock
        self.encoder_pub = publisher(self.tuning, '/sensor/encoder/servo', JointState, SIMULATOR_STALL_GUARD)
        self.clock_pub = None
        self._set_time = None
        if use_sim_time:
            self.clock_pub = publisher(self.tuning, '/clock', Clock, SIMULATOR_STALL_GUARD)
            self._clock_msg = Clock()
            self._set_time = take_over_clock(self.tuning)
        self.command_sub = rospy.Subscriber('/motor/servo', Float64, self._on_command, queue_size=1,
                                            tcp_nodelay=True)

    def _on_command(self, msg):
        self.sim.hand_over(msg.data)

    def publish_clock(self, ns):
        # One message, updated in place: the publisher is synchronous and not latched, so it is serialised
        # here and now, and the loop saves building a Clock and a Time at every step (a fifth of its cost).
        t = self._clock_msg.clock
        t.secs, t.nsecs = divmod(ns, 1000000000)
        self.clock_pub.publish(self._clock_msg)

    def publish_encoder(self, stamp_ns, position, velocity):
        if self._set_time is not None:
            # this node's own ROS time (its log stamps), at the encoder's rate rather than the clock's
            self._set_time(stamp(self.clock.now_ns))
        self.encoder_pub.publish(joint_state.fill(JointState(), stamp(stamp_ns), [self.plant.joint_name],
                                                  [position], [velocity]))

    def run(self):
        self.sim.run(lambda: not rospy.is_shutdown(), self.publish_clock, self.publish_encoder,
                     lambda: rospy.get_rostime().to_nsec())

    def close(self):
        self.sim.close()
        self.log.flush()


def main(argv=None):
    run_simulator('servo_sim', PARAMS, ServoSim, argv)


if __name__ == '__main__':
    main()
