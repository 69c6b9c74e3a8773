"""The servo simulator node (``servo_sim``): a PyBullet servo standing in for the chapter's V-REP scene.

Subscribes ``/motor/servo`` (std_msgs/Float64: target angle in position mode, target speed in velocity
mode). Publishes ``/sensor/encoder/servo`` (sensor_msgs/JointState: name, position, velocity, header.stamp =
the time the reading was sampled) at ``~encoder_rate``, and with ``/use_sim_time`` true ``/clock``
(rosgraph_msgs/Clock) at ``~clock_rate``, pacing the simulation by ``~real_time_factor``. Without sim time it
runs in real time on wall time and publishes no clock. See docs/servo_sim.md for the parameters and figures.

A command older than ``~command_timeout`` (simulated seconds, counted in physics steps) is replaced by the
safe one: velocity 0, or hold the measured angle in position mode, with one warning each time (the controller
is gone or cut off; the servo must not run on into its end stop).

The subscriber callback only hands the command over; the stepping loop in the main thread does the work.

:ROS Parameters:
    The list that follows here (see ``pydoc``) is appended from the specs (``PARAMS``), so that it cannot
    drift from them: each name, its default and its meaning with the unit.
"""
import collections
import math
import random
import threading
import time

from tutorial_controller import params as P
from tutorial_controller.control.log_lines import LineWriter
from tutorial_controller.sim.watchdog import CommandWatchdog, timeout_steps
from tutorial_controller.ros.realtime import priority_param
from tutorial_controller.ros.tuning import SIMULATOR_STALL_GUARD, TUNING_PARAM, Tuning, publisher
from tutorial_controller.ros.tuning.clock import take_over_clock
from tutorial_controller.ros.simulator import WallThrottle, run_simulator, stamp
from tutorial_controller.servo.plant import COMMAND_MODES, DEFAULT_JOINT, ServoPlant, default_urdf_path
from tutorial_controller.sim.clock import Schedule, SimClock, to_ns

PARAMS = [
    P.Param('command_mode', 'velocity', str, P.one_of(*COMMAND_MODES),
            'what /motor/servo means: target angle (position) or target speed (velocity)'),
    P.Param('physics_rate', 1000.0, float, P.positive, 'physics steps per simulated second'),
    P.Param('real_time_factor', 1.0, float, None,
            'simulated seconds per wall second with /use_sim_time; <= 0: as fast as possible'),
    P.Param('gui', False, bool, None, 'open the PyBullet GUI'),
    P.Param('urdf', '', str, None, 'URDF path; empty: the package\'s urdf/servo.urdf'),
    P.Param('joint_name', DEFAULT_JOINT, str, None, 'the driven joint, and the name in the JointState'),
    P.Param('initial_position', 0.0, float, None, 'joint angle at start, rad'),
    P.Param('position_bandwidth', 8.0, float, P.positive, 'position mode: loop gain, (rad/s) per rad of error'),
    P.Param('command_bias', 0.0, float, None,
            'added to every command (rad/s or rad): a constant disturbance that only an integral removes'),
    P.Param('encoder_rate', 100.0, float, P.positive, 'encoder readings per simulated second'),
    P.Param('encoder_delay', 0.0, float, P.non_negative, 'age of the published reading, s'),
    P.Param('encoder_noise', 0.0, float, P.non_negative, 'std dev of Gaussian noise on the position, rad'),
    P.Param('seed', 0, int, None, 'seed of the encoder noise'),
    P.Param('clock_rate', 1000.0, float, P.positive, '/clock messages per simulated second (sim time only)'),
    P.Param('start_time', 0.0, float, P.non_negative, 'simulated time at start, s'),
    priority_param("the simulator's"),
    TUNING_PARAM,
    P.Param('command_timeout', 0.2, float, P.non_negative,
            'a command older than this (s of sim time) is replaced by the safe one (velocity 0, or hold the '
            'measured angle); 0: never'),
]

if __doc__:   # absent under python -OO
    __doc__ += ''.join('\n    ``~%s`` (default %r): %s' % (p.name, p.default, p.doc) for p in PARAMS)


def encoder_delay_steps(delay_s, step_s):
    return int(round(delay_s / step_s))


class ServoSim(object):
    def __init__(self, cfg, use_sim_time):
        import rospy
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import JointState
        from std_msgs.msg import Float64
        self._rospy, self._Clock, self._JointState = rospy, Clock, JointState
        self.cfg = cfg
        self.tuning = Tuning(cfg['transport_tuning'])
        self.use_sim_time = use_sim_time
        self.step_s = 1.0 / cfg['physics_rate']
        self.plant = ServoPlant(cfg['urdf'] or default_urdf_path(), command_mode=cfg['command_mode'],
                                time_step=self.step_s, joint_name=cfg['joint_name'],
                                initial_position=cfg['initial_position'],
                                position_bandwidth=cfg['position_bandwidth'], gui=cfg['gui'],
                                command_bias=cfg['command_bias'])
        rtf = cfg['real_time_factor'] if use_sim_time else 1.0
        if not use_sim_time and cfg['real_time_factor'] != 1.0:
            rospy.logwarn('servo_sim: /use_sim_time is false, so it runs in real time (~real_time_factor %g '
                          'ignored)', cfg['real_time_factor'])
        self.clock = SimClock(self.step_s, real_time_factor=rtf, start_ns=to_ns(cfg['start_time']))
        self.encoder_schedule = Schedule(cfg['encoder_rate'], self.step_s)
        self.clock_schedule = Schedule(cfg['clock_rate'], self.step_s)
        if abs(self.encoder_schedule.rate_hz - cfg['encoder_rate']) > 1e-6 * cfg['encoder_rate']:
            rospy.logwarn('servo_sim: ~encoder_rate %g Hz is not a divisor of ~physics_rate %g Hz: publishing at '
                          '%g Hz', cfg['encoder_rate'], cfg['physics_rate'], self.encoder_schedule.rate_hz)
        self.delay_steps = encoder_delay_steps(cfg['encoder_delay'], self.step_s)
        self._samples = collections.deque(maxlen=self.delay_steps + 1)
        self._rng = random.Random(cfg['seed'])
        self._noise = cfg['encoder_noise']

        self._lock = threading.Lock()
        self._pending = None
        self._warn_bad = WallThrottle(2.0)
        self._warn_timeout = WallThrottle(2.0)
        self._lines = LineWriter('servo_sim log')   # the loop's warnings: a stopped terminal must not stop it
        self._lines.start()
        self.rejected = 0
        self.watchdog = CommandWatchdog(timeout_steps(cfg['command_timeout'], self.step_s))

        self.encoder_pub = publisher(self.tuning, '/sensor/encoder/servo', JointState, SIMULATOR_STALL_GUARD)
        self.clock_pub = None
        self._set_time = None
        if use_sim_time:
            self.clock_pub = publisher(self.tuning, '/clock', Clock, SIMULATOR_STALL_GUARD)
            self._clock_msg = Clock()
            self._set_time = take_over_clock(self.tuning)
        self.command_sub = rospy.Subscriber('/motor/servo', Float64, self._on_command, queue_size=1,
                                            tcp_nodelay=True)

    # --- ROS side -----------------------------------------------------------------------------------
    def _on_command(self, msg):
        with self._lock:
            self._pending = msg.data

    def _take_command(self):
        with self._lock:
            value, self._pending = self._pending, None
        return value

    def publish_clock(self):
        # One message, updated in place: the publisher is synchronous and not latched, so it is serialised
        # here and now, and the loop saves building a Clock and a Time at every step (a fifth of its cost).
        t = self._clock_msg.clock
        t.secs, t.nsecs = divmod(self.clock.now_ns, 1000000000)
        self.clock_pub.publish(self._clock_msg)

    def _sample(self):
        if self.use_sim_time:
            t = stamp(self.clock.now_ns)
        else:
            t = self._rospy.get_rostime()
        return t, self.plant.position, self.plant.velocity

    def publish_encoder(self, sample):
        t, position, velocity = sample
        if self._noise > 0:
            position += self._rng.gauss(0.0, self._noise)
        if self._set_time is not None:
            # this node's own ROS time (its log stamps), at the encoder's rate rather than the clock's
            self._set_time(stamp(self.clock.now_ns))
        msg = self._JointState()
        msg.header.stamp = t
        msg.name = [self.plant.joint_name]
        msg.position = [position]
        msg.velocity = [velocity]
        self.encoder_pub.publish(msg)

    # --- the loop -----------------------------------------------------------------------------------
    def run(self):
        rospy = self._rospy
        rospy.loginfo('servo_sim: %s mode, physics %g Hz, encoder %g Hz (delay %g s, noise %g rad), %s',
                      self.cfg['command_mode'], self.cfg['physics_rate'], self.encoder_schedule.rate_hz,
                      self.delay_steps * self.step_s, self._noise,
                      ('sim time: /clock at %g Hz, real-time factor %s' % (
                          self.clock_schedule.rate_hz,
                          self.clock.real_time_factor if self.clock.pacing else 'unlimited'))
                      if self.use_sim_time else 'wall time, real time')
        if self.use_sim_time:
            self.publish_clock()      # before the first step, so nodes waiting for time start
        self._samples.append(self._sample())
        self.publish_encoder(self._samples[0])
        self.clock.reset(self.clock.start_ns)   # pace from now, not from construction
        wall0, cpu0 = time.monotonic(), time.process_time()
        try:
            self._loop()
        finally:
            wall, cpu = time.monotonic() - wall0, time.process_time() - cpu0
            sim = self.clock.step_index * self.step_s
            self._lines.flush(0.5)
            rospy.loginfo('servo_sim: ran %.3f s simulated in %.3f s wall (real-time factor %.2f), CPU %.3f s '
                          '(%.3f s per simulated s), %d pacing overruns, %d commands ignored, %d command timeouts '
                          '(longest wait between commands in time %.3f s)',
                          sim, wall, sim / wall if wall > 0 else math.inf, cpu, cpu / sim if sim > 0 else 0.0,
                          self.clock.overruns, self.rejected, self.watchdog.stops,
                          self.watchdog.longest_gap_steps * self.step_s)

    def _loop(self):
        rospy = self._rospy
        plant, clock = self.plant, self.clock
        delayed = self.delay_steps > 0
        watchdog = self.watchdog
        while not rospy.is_shutdown():
            command = self._take_command()
            if command is not None:
                if plant.set_command(command):
                    watchdog.commanded(clock.step_index)
                else:
                    self.rejected += 1
                    if self._warn_bad():
                        self._lines.put(rospy.logwarn, 'servo_sim: ignored a non-finite command on /motor/servo (%r); '
                                        'keeping %g (%d ignored so far)', command, plant.command, self.rejected)
            elif watchdog.expired(clock.step_index):
                plant.hold()
                if self._warn_timeout():
                    self._lines.put(rospy.logwarn, 'servo_sim: no command on /motor/servo for %g s (~command_timeout): '
                                    '%s (%d timeouts so far)', self.cfg['command_timeout'],
                                    'holding %.4f rad' % plant.command if self.cfg['command_mode'] == 'position'
                                    else 'stopped (velocity 0)', watchdog.stops)
            plant.step()
            k = clock.tick()
            if delayed:
                self._samples.append(self._sample())
            if self.clock_pub is not None and self.clock_schedule.due(k):
                self.publish_clock()
            if self.encoder_schedule.due(k):
                self.publish_encoder(self._samples[0] if delayed else self._sample())

    def close(self):
        self.plant.close()


def main(argv=None):
    run_simulator('servo_sim', PARAMS, ServoSim, argv)


if __name__ == '__main__':
    main()
