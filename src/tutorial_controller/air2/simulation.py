"""The AIR-2 simulator without its middleware (no rospy, no rclpy): parameters, command hand-over, the
per-wheel command timeout, the sensor models and the stepping loop, shared by the rospy node
(``sim_node``) and the rclpy one (``ros2_sim``), which supply only the transport.

``Air2Simulation(cfg, use_sim_time, log, sim_time_switch)``: ``cfg`` the validated ``PARAMS``; ``log`` has
``info(text)`` and ``warn(text)``. ``hand_over((kind, wheel), value)`` is all a command callback does
(``kind`` 'wheel' or 'steer', ``wheel`` the index in ``kinematics.WHEELS``); the loop applies it.
``run(running, publish_clock, publish_marker, outputs, now_ns)`` steps until ``running()`` is False:
``publish_clock(ns)`` on the ``~clock_rate`` grid with sim time, ``publish_marker()`` once at the start,
``outputs`` maps 'joint_state', 'imu' and 'ground_truth' to a ``publish(stamp_ns)`` each, called on its
schedule; ``now_ns()`` is the middleware's time, for the stamps without sim time. The readings to publish:
``plant.joint_states()``, ``imu()``, ``ground_truth()``; ``air2.messages`` fills them into messages.
"""
import math
import threading
import time

import numpy as np

from tutorial_controller import params as P
from tutorial_controller.air2.kinematics import STEER_COMMAND, WHEEL_COMMAND, WHEELS
from tutorial_controller.air2.plant import PHYSICAL_PARAMS, Air2Plant, body_twist, default_urdf_path, imu_reading
from tutorial_controller.params import priority_param
from tutorial_controller.sim.clock import Schedule, SimClock, run_summary, to_ns
from tutorial_controller.sim.throttle import WallThrottle

GROUND_TRUTH_TOPIC = 'ground_truth/odom'
TANK_MARKER_TOPIC = 'tank_marker'

NODE_PARAMS = [
    P.Param('physics_rate', 200.0, float, P.positive, 'physics steps per simulated second'),
    P.Param('real_time_factor', 1.0, float, None,
            'simulated seconds per wall second with /use_sim_time; <= 0: as fast as possible'),
    P.Param('gui', False, bool, None, 'open the PyBullet GUI'),
    P.Param('urdf', '', str, None, 'URDF path; empty: the package\'s urdf/air2.urdf'),
    P.Param('joint_state_rate', 50.0, float, P.positive, 'encoder readings (joint_states) per simulated s'),
    P.Param('imu_rate', 100.0, float, P.positive, 'IMU readings per simulated second'),
    P.Param('imu_gyro_noise', 0.02, float, P.non_negative, 'std dev of the gyro noise, rad/s'),
    P.Param('imu_accel_noise', 0.1, float, P.non_negative, 'std dev of the accelerometer noise, m/s^2'),
    P.Param('ground_truth_rate', 50.0, float, P.positive, 'ground_truth/odom (and TF) per simulated second'),
    P.Param('clock_rate', 100.0, float, P.positive,
            '/clock messages per simulated second (sim time only); the controllers tick at 100 Hz, and each '
            '/clock goes to every node: at 200 Hz it was 80 percent of the sends'),
    P.Param('seed', 0, int, None, 'seed of the IMU noise'),
    priority_param("the simulator's"),
    P.Param('command_timeout', 1.0, float, P.non_negative,
            'a wheel speed command older than this (s of sim time) is replaced by a hold; 0: never'),
    P.Param('publish_tf', True, bool, None, 'broadcast world -> base_link from the ground truth'),
    P.Param('world_frame', 'world', str, None, 'frame of the tank (origin at its centre)'),
    P.Param('base_frame', 'base_link', str, None, 'the body frame (the URDF\'s root link)'),
    P.Param('start_time', 0.0, float, P.non_negative, 'simulated time at start, s'),
]
PARAMS = NODE_PARAMS + PHYSICAL_PARAMS
OUTPUTS = ('joint_state', 'imu', 'ground_truth')


class Air2Simulation(object):
    def __init__(self, cfg, use_sim_time, log, sim_time_switch='/use_sim_time'):
        self.cfg, self.use_sim_time, self.log = cfg, use_sim_time, log
        self.step_s = 1.0 / cfg['physics_rate']
        self.plant = Air2Plant(cfg['urdf'] or default_urdf_path(), cfg, self.step_s, gui=cfg['gui'])
        rtf = cfg['real_time_factor'] if use_sim_time else 1.0
        if not use_sim_time and cfg['real_time_factor'] != 1.0:
            log.warn('air2_sim: %s is false, so it runs in real time (~real_time_factor %g ignored)'
                     % (sim_time_switch, cfg['real_time_factor']))
        self.clock = SimClock(self.step_s, real_time_factor=rtf, start_ns=to_ns(cfg['start_time']))
        self.schedules = {}
        for name in OUTPUTS + ('clock',):
            wanted = cfg[name + '_rate']
            schedule = self.schedules[name] = Schedule(wanted, self.step_s)
            if abs(schedule.rate_hz - wanted) > 1e-6 * wanted:
                log.warn('air2_sim: ~%s_rate %g Hz does not divide ~physics_rate %g Hz: publishing at %g Hz'
                         % (name, wanted, cfg['physics_rate'], schedule.rate_hz))
        self.imu_period = self.schedules['imu'].period_steps * self.step_s
        self._rng = np.random.default_rng(cfg['seed'])
        self._previous_velocity = None
        self.timeout_steps = int(round(cfg['command_timeout'] / self.step_s)) if cfg['command_timeout'] > 0 else 0
        self._last_wheel_command = [0] * 4   # step index of each wheel's latest speed command
        self._lock = threading.Lock()
        self._pending = {}
        self._warn = {kind: WallThrottle(2.0) for kind in ('bad', 'clipped', 'timeout')}

    # --- commands (callbacks only hand over; the stepping loop applies) ----------------------------
    def hand_over(self, key, value):
        with self._lock:
            self._pending[key] = value

    def apply_commands(self, step):
        with self._lock:
            pending, self._pending = self._pending, {}
        log = self.log
        for (kind, i), value in pending.items():
            topic = (WHEEL_COMMAND if kind == 'wheel' else STEER_COMMAND) % WHEELS[i]
            if not math.isfinite(value):
                if self._warn['bad']():
                    log.warn('air2_sim: ignored the non-finite command %r on %s' % (value, topic))
                continue
            if kind == 'wheel':
                applied = self.plant.command_wheel_speed(i, value)
                self._last_wheel_command[i] = step
            else:
                applied = self.plant.command_steering(i, value)
            if applied != value and self._warn['clipped']():
                log.warn('air2_sim: %s = %g is outside the joint\'s limits: clipped to %g' % (topic, value, applied))
        if self.timeout_steps:
            for i in range(4):
                if self.plant.wheel_speeds[i] != 0.0 and step - self._last_wheel_command[i] > self.timeout_steps:
                    self.plant.command_wheel_speed(i, 0.0)
                    if self._warn['timeout']():
                        log.warn('air2_sim: no command on %s for %g s: wheel stopped and held'
                                 % (WHEEL_COMMAND % WHEELS[i], self.cfg['command_timeout']))

    # --- readings -----------------------------------------------------------------------------------
    def imu(self):
        """(orientation xyzw, gyro, accel): the IMU now, in the body frame, noise added."""
        _, orientation, linear, angular = self.plant.base_state()
        previous = linear if self._previous_velocity is None else self._previous_velocity
        self._previous_velocity = linear
        rotation = self.plant.rotation(orientation)
        gyro, accel = imu_reading(rotation, linear, previous, self.imu_period, angular, self.cfg['gravity'])
        gyro = gyro + self._rng.normal(0.0, self.cfg['imu_gyro_noise'], 3)
        accel = accel + self._rng.normal(0.0, self.cfg['imu_accel_noise'], 3)
        return orientation, gyro, accel

    def ground_truth(self):
        """(position, orientation xyzw) in the world, (linear, angular) velocity in the body frame."""
        position, orientation, linear, angular = self.plant.base_state()
        body_linear, body_angular = body_twist(self.plant.rotation(orientation), linear, angular)
        return position, orientation, body_linear, body_angular

    # --- the loop -----------------------------------------------------------------------------------
    def run(self, running, publish_clock, publish_marker, outputs, now_ns):
        cfg = self.cfg
        self.log.info('air2_sim: tank %.1f m across, start at latitude %g deg, adhesion %s; physics %g Hz; '
                      'joint_states %g Hz, imu %g Hz (noise %g rad/s, %g m/s^2), ground truth %g Hz; %s' % (
                          2 * cfg['tank_radius'], cfg['start_latitude'],
                          ('F0 %g N per wheel' % cfg['adhesion_peak_force']) if cfg['adhesion'] else 'OFF',
                          cfg['physics_rate'], self.schedules['joint_state'].rate_hz,
                          self.schedules['imu'].rate_hz, cfg['imu_gyro_noise'], cfg['imu_accel_noise'],
                          self.schedules['ground_truth'].rate_hz,
                          ('sim time: /clock at %g Hz, real-time factor %s' % (
                              self.schedules['clock'].rate_hz,
                              self.clock.real_time_factor if self.clock.pacing else 'unlimited'))
                          if self.use_sim_time else 'wall time, real time'))
        if self.use_sim_time:
            publish_clock(self.clock.now_ns)      # before the first step, so nodes waiting for time start
        publish_marker()
        scheduled = [(self.schedules[name], outputs[name]) for name in OUTPUTS]
        now = (lambda: self.clock.now_ns) if self.use_sim_time else now_ns
        t = now()
        for _, publish in scheduled:
            publish(t)
        self.clock.reset(self.clock.start_ns)   # pace from now, not from construction
        wall0, cpu0 = time.monotonic(), time.process_time()
        try:
            self._loop(running, publish_clock if self.use_sim_time else None, scheduled, now)
        finally:
            self.log.info('air2_sim: ' + run_summary(self.clock, time.monotonic() - wall0, time.process_time() - cpu0))

    def _loop(self, running, publish_clock, scheduled, now):
        clock_schedule = self.schedules['clock']
        plant, clock = self.plant, self.clock
        while running():
            self.apply_commands(clock.step_index)
            plant.step()
            k = clock.tick()
            if publish_clock is not None and clock_schedule.due(k):
                publish_clock(clock.now_ns)
            due = [publish for schedule, publish in scheduled if schedule.due(k)]
            if due:
                t = now()
                for publish in due:
                    publish(t)

    def close(self):
        self.plant.close()
