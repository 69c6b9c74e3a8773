"""AIR-2's control server without its middleware (no rospy, no rclpy): its params, the controller built
from them, and what its sensor callbacks do with a message. Both servers (``ros1.air2.server`` on rospy,
``ros2.air2.server`` on rclpy) are built on these.

``AIR2_SETTINGS``: the params beside the middleware's server params (documented in ``ros1.air2.server``);
``build_control(settings)``: the pure ``motion_control.ScheduledFuzzyControl``; ``Air2Inputs(readings,
settings)``: the sensor messages' values into the readings (``odometry``, ``imu``, ``joint_states``: each
returns None, or the warning to log for a message it ignored).
"""
import math
import os
import threading

import yaml

from tutorial_controller import params as P
from tutorial_controller.air2 import motion_control as mc
from tutorial_controller.air2.filters import LowPass, SampleClock
from tutorial_controller.air2.kinematics import GEOMETRY_PARAMS, STEER_JOINTS, WHEEL_JOINTS, CrossKinematics
from tutorial_controller.air2.sequencer import StopSteerDrive
from tutorial_controller.air2.switcher import Switcher
from tutorial_controller.joint_state import JointStateError, JointStateReader
from tutorial_controller.resources import package_file


ACTION_NAME = 'air2_control'
CONTROL_CONFIG = package_file('config', 'air2_control.yaml')


def tuned_gains(path=CONTROL_CONFIG):
    """The per-mode law gains tuned for the shipped definitions (config/air2_control.yaml's ``gains``)."""
    with open(path) as config:
        return yaml.safe_load(config)['gains']


def _is_file(value):
    return None if os.path.isfile(value) else 'no such file'


def _is_gains(value):
    if not isinstance(value, dict):
        return 'must be a mapping mode -> {wheel: gain, steering: gain}'
    for mode, gains in value.items():
        if mode not in mc.MOTION_MODES or not isinstance(gains, dict) or set(gains) - {'wheel', 'steering'}:
            return 'entry %r: expected one of %s -> {wheel: g, steering: g}' % (mode, ', '.join(mc.MOTION_MODES))
        for gain in gains.values():
            if isinstance(gain, bool) or not isinstance(gain, (int, float)) or not (math.isfinite(gain) and gain > 0):
                return 'entry %r: gains must be finite numbers > 0' % mode
    return None


AIR2_SETTINGS = [
    P.Param('feedback_rate', 20.0, float, P.non_negative, 'action feedback per s; 0: every step'),
    P.Param('sensor_timeout', 0.5, float, P.positive, 's of sensor silence that aborts a goal'),
    P.Param('linear_threshold', 0.002, float, P.positive, 'm/s'),
    P.Param('angular_threshold', 0.005, float, P.positive, 'rad/s'),
    P.Param('max_linear_speed', 0.1, float, P.positive, 'm/s'),
    P.Param('max_angular_speed', 0.2, float, P.positive, 'rad/s'),
    P.Param('max_wheel_speed', 4.0, float, P.positive, 'rad/s'),
    P.Param('stop_speed', 0.05, float, P.positive, 'rad/s'),
    P.Param('stop_timeout', 1.0, float, P.non_negative, 's; 0: wait for the encoders for ever'),
    P.Param('steer_tolerance', 0.03, float, P.positive, 'rad'),
    P.Param('resteer_threshold', 0.05, float, P.positive, 'rad'),
    P.Param('imu_time_constant', 0.5, float, P.positive, 's'),
    P.Param('wheel_definition', package_file('config', 'fuzzy', 'air2_wheel_speed.yaml'), str, _is_file),
    P.Param('steering_definition', package_file('config', 'fuzzy', 'air2_steering.yaml'), str, _is_file),
    P.Param('gains', P.Lazy(tuned_gains), dict, _is_gains, 'mode -> {wheel, steering} law gains'),
    P.Param('goal_tolerance', 0.0, float, P.non_negative, 'fraction of the set-point; 0: until preempted'),
    P.Param('settle_time', 1.0, float, P.non_negative, 's'),
] + GEOMETRY_PARAMS


def build_control(settings):
    """The pure controller from validated settings (also used by the bench)."""
    kinematics = CrossKinematics(settings['half_span'], settings['wheel_radius'])
    switcher = Switcher(settings['linear_threshold'], settings['angular_threshold'],
                        settings['max_linear_speed'], settings['max_angular_speed'])
    sequencer = StopSteerDrive(settings['stop_speed'], settings['steer_tolerance'], settings['resteer_threshold'],
                               settings['stop_timeout'])
    return mc.build(kinematics, switcher, sequencer, settings['wheel_definition'],
                    settings['steering_definition'], settings['gains'], settings['max_wheel_speed'])


class Air2Inputs(object):
    """See the module docstring. Called from the middleware's receive threads: only leaf locks."""

    def __init__(self, readings, settings):
        self._readings = readings
        self._imu_lock = threading.Lock()      # leaf lock of the IMU filter's state
        self._imu_filter = LowPass(settings['imu_time_constant'])
        self._imu_clock = SampleClock()        # the filter's dt: header stamps, else reception times
        self._joint_reader = JointStateReader(STEER_JOINTS + WHEEL_JOINTS)

    def odometry(self, xi, now):
        if not all(math.isfinite(v) for v in xi):
            return 'non-finite odometry %r ignored' % (xi,)
        self._readings.put('odom', xi, now)
        return None

    def imu(self, stamp, theta_dot, received):
        """``stamp``: the message's header stamp, s; ``received``: ROS time now, s."""
        with self._imu_lock:
            dt = self._imu_clock.step(stamp, received)
            if dt is None:   # time jumped back: restart the filter
                self._imu_filter.reset()
                dt = 0.0
            value = self._imu_filter.update(theta_dot, dt)
        if value is None:
            return 'non-finite IMU theta_dot ignored'
        self._readings.put('imu', value, received)
        return None

    def joint_states(self, names, position, velocity, now):
        try:
            joints = self._joint_reader.read(names, position=position, velocity=velocity)
        except JointStateError as error:
            return 'joint_states ignored: %s' % error
        steers = len(STEER_JOINTS)
        reading = (joints['position'][:steers], joints['velocity'][:steers], joints['velocity'][steers:])
        self._readings.put('joint_states', reading, now)
        return None
