"""The servo simulator without its middleware (no rospy, no rclpy): parameters, command hand-over, the
command watchdog, the encoder model and the stepping loop, shared by the rospy node (``sim_node``) and the
rclpy one (``ros2_sim``), which supply only the transport.

``ServoSimulation(cfg, use_sim_time, log, sim_time_switch)``: ``cfg`` the validated ``PARAMS``; ``log`` has
``info(text)`` and ``warn(text)``; ``sim_time_switch`` names the middleware's sim-time switch in warnings. ``hand_over(value)`` is all a command callback does (the loop applies it).
``run(running, publish_clock, publish_encoder, now_ns)`` steps until ``running()`` is False:
``publish_clock(ns)`` on the ``~clock_rate`` grid with sim time, ``publish_encoder(stamp_ns, position,
velocity)`` on the ``~encoder_rate`` grid (stamp: when the reading was sampled), ``now_ns()`` the
middleware's time, used for the stamps without sim time. ``close()`` ends the physics.

A command older than ``~command_timeout`` (simulated seconds, counted in physics steps) is replaced by the
safe one: velocity 0, or hold the measured angle in position mode, with one warning each time (the
controller is gone or cut off; the servo must not run on into its end stop).
"""
import collections
import random
import time

from tutorial_controller import params as P
from tutorial_controller.params import priority_param
from tutorial_controller.servo.plant import COMMAND_MODES, DEFAULT_JOINT, ServoPlant, default_urdf_path
from tutorial_controller.sim.clock import Schedule, SimClock, run_summary, to_ns
from tutorial_controller.sim.throttle import WallThrottle
from tutorial_controller.sim.watchdog import CommandWatchdog, timeout_steps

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
    P.Param('command_timeout', 0.2, float, P.non_negative,
            'a command older than this (s of sim time) is replaced by the safe one (velocity 0, or hold the '
            'measured angle); 0: never'),
]


def encoder_delay_steps(delay_s, step_s):
    return int(round(delay_s / step_s))


class ServoSimulation(object):
    def __init__(self, cfg, use_sim_time, log, sim_time_switch='/use_sim_time'):
        self.cfg, self.use_sim_time, self.log = cfg, use_sim_time, log
        self.step_s = 1.0 / cfg['physics_rate']
        self.plant = ServoPlant(cfg['urdf'] or default_urdf_path(), command_mode=cfg['command_mode'],
                                time_step=self.step_s, joint_name=cfg['joint_name'],
                                initial_position=cfg['initial_position'],
                                position_bandwidth=cfg['position_bandwidth'], gui=cfg['gui'],
                                command_bias=cfg['command_bias'])
        rtf = cfg['real_time_factor'] if use_sim_time else 1.0
        if not use_sim_time and cfg['real_time_factor'] != 1.0:
            log.warn('servo_sim: %s is false, so it runs in real time (~real_time_factor %g ignored)'
                     % (sim_time_switch, cfg['real_time_factor']))
        self.clock = SimClock(self.step_s, real_time_factor=rtf, start_ns=to_ns(cfg['start_time']))
        self.encoder_schedule = Schedule(cfg['encoder_rate'], self.step_s)
        self.clock_schedule = Schedule(cfg['clock_rate'], self.step_s)
        if abs(self.encoder_schedule.rate_hz - cfg['encoder_rate']) > 1e-6 * cfg['encoder_rate']:
            log.warn('servo_sim: ~encoder_rate %g Hz is not a divisor of ~physics_rate %g Hz: publishing at '
                     '%g Hz' % (cfg['encoder_rate'], cfg['physics_rate'], self.encoder_schedule.rate_hz))
        self.delay_steps = encoder_delay_steps(cfg['encoder_delay'], self.step_s)
        self._samples = collections.deque(maxlen=self.delay_steps + 1)
        self._rng = random.Random(cfg['seed'])
        self._noise = cfg['encoder_noise']
        self._pending = collections.deque(maxlen=1)   # the latest command; append and pop are atomic
        self._warn_bad = WallThrottle(2.0)
        self._warn_timeout = WallThrottle(2.0)
        self.rejected = 0
        self.watchdog = CommandWatchdog(timeout_steps(cfg['command_timeout'], self.step_s))

    # --- commands (a callback only hands over; the loop applies) ------------------------------------
    def hand_over(self, value):
        self._pending.append(value)

    # --- the loop -----------------------------------------------------------------------------------
    def run(self, running, publish_clock, publish_encoder, now_ns):
        self.log.info('servo_sim: %s mode, physics %g Hz, encoder %g Hz (delay %g s, noise %g rad), %s' % (
            self.cfg['command_mode'], self.cfg['physics_rate'], self.encoder_schedule.rate_hz,
            self.delay_steps * self.step_s, self._noise,
            ('sim time: /clock at %g Hz, real-time factor %s' % (
                self.clock_schedule.rate_hz, self.clock.real_time_factor if self.clock.pacing else 'unlimited'))
            if self.use_sim_time else 'wall time, real time'))
        sample = self._sampler(now_ns)

        def publish(reading):
            stamp_ns, position, velocity = reading
            if self._noise > 0:
                position += self._rng.gauss(0.0, self._noise)
            publish_encoder(stamp_ns, position, velocity)

        if self.use_sim_time:
            publish_clock(self.clock.now_ns)      # before the first step, so nodes waiting for time start
        self._samples.append(sample())
        publish(self._samples[0])
        self.clock.reset(self.clock.start_ns)   # pace from now, not from construction
        wall0, cpu0 = time.monotonic(), time.process_time()
        try:
            self._loop(running, publish_clock if self.use_sim_time else None, publish, sample)
        finally:
            self.log.info('servo_sim: %s, %d commands ignored, %d command timeouts (longest wait between commands '
                          'in time %.3f s)' % (run_summary(self.clock, time.monotonic() - wall0,
                                                           time.process_time() - cpu0),
                                               self.rejected, self.watchdog.stops,
                                               self.watchdog.longest_gap_steps * self.step_s))

    def _sampler(self, now_ns):
        plant, clock = self.plant, self.clock
        if self.use_sim_time:
            return lambda: (clock.now_ns, plant.position, plant.velocity)
        return lambda: (now_ns(), plant.position, plant.velocity)

    def _loop(self, running, publish_clock, publish, sample):
        # The loop runs a thousand times a simulated second and more: what it calls is looked up once.
        plant, clock, watchdog, log, pending = self.plant, self.clock, self.watchdog, self.log, self._pending
        step, tick, expired = plant.step, clock.tick, watchdog.expired
        clock_every = self.clock_schedule.period_steps if publish_clock is not None else 0
        encoder_every = self.encoder_schedule.period_steps
        delayed = self.delay_steps > 0
        while running():
            if pending:
                command = pending.pop()
                if plant.set_command(command):
                    watchdog.commanded(clock.step_index)
                else:
                    self.rejected += 1
                    if self._warn_bad():
                        log.warn('servo_sim: ignored a non-finite command on /motor/servo (%r); keeping %g '
                                 '(%d ignored so far)' % (command, plant.command, self.rejected))
            elif expired(clock.step_index):
                plant.hold()
                if self._warn_timeout():
                    log.warn('servo_sim: no command on /motor/servo for %g s (~command_timeout): %s (%d '
                             'timeouts so far)' % (self.cfg['command_timeout'],
                                                   'holding %.4f rad' % plant.command
                                                   if self.cfg['command_mode'] == 'position'
                                                   else 'stopped (velocity 0)', watchdog.stops))
            step()
            k = tick()
            if delayed:
                self._samples.append(sample())
            if clock_every and k % clock_every == 0:
                publish_clock(clock.now_ns)
            if encoder_every and k % encoder_every == 0:
                publish(self._samples[0] if delayed else sample())

    def close(self):
        self.plant.close()
