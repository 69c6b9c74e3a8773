"""AIR-2's scheduled fuzzy controllers as an ActionLib server (node ``air2_server``, action ``air2_control``).

The ROS glue of ``motion_control.ScheduledFuzzyControl`` (switcher, stop-steer-drive sequencer and the
three motion controllers of 8 fuzzy controllers each). A goal is the chapter's xi_G (body x_dot, y_dot,
theta_dot); it runs until preempted, as the chapter's servers do (opt-in success with ``~goal_tolerance``).

Goals are taken in the goal callback (as ``servo_server`` does): a new goal preempts the running one and
its first step is computed at once; a control thread on ``rospy.Rate`` runs the following steps. Because
the control state (sequencer phase, servo commands) lives on across goals, a new goal at any moment -
mid-steering included - continues from where the actuators are: the wheels only drive once every servo
is at the new goal's angle. Every goal ends in a terminal state with a reason:

* aborted: a non-finite goal or one beyond ``~max_linear_speed``/``~max_angular_speed``; odometry, IMU or
  joint_states older than ``~sensor_timeout`` (at the start or at any step); the server shutting down;
* preempted: by a new goal, or canceled (the wheels are stopped);
* succeeded (opt-in): every commanded component within ``~goal_tolerance`` (a fraction of it) of the
  feedback for ``~settle_time``.

Every end but a preemption by a new goal stops the wheels (speed 0, which the simulator holds) and holds
the servos at their last commands.

A ROS time jump back (a simulator restart) aborts the active goal ("ROS time jumped back ..."), stops the
wheels and resets the sequencer and motion controllers (the new world starts from its measured steering);
readings received before the jump are dropped, so a new goal waits for fresh ones, and new goals on the
new clock are taken (``restartable_action_server``).

:ROS Parameters:
    ``~rate`` (float, 100.0): control rate, Hz (ROS time).
    ``~feedback_rate`` (float, 20.0): action feedback messages per second (a change of mode or phase is
    sent at once); 0: every control step. Feedback at 100 Hz doubled the server's CPU for no reader.
    ``~sensor_timeout`` (float, 0.5): s of silence of odom, imu or joint_states that aborts the goal.
    ``~linear_threshold`` (float, 0.002), ``~angular_threshold`` (float, 0.005): m/s, rad/s above which
    the switcher counts a component as commanded.
    ``~max_linear_speed`` (float, 0.1), ``~max_angular_speed`` (float, 0.2): m/s, rad/s; goals beyond
    are aborted (the chapter's inspection speeds; the first AIR was capped at 0.1 m/s).
    ``~max_wheel_speed`` (float, 4.0): rad/s, wheel commands are clamped to it (the URDF's limit).
    ``~wheel_radius`` (float, 0.05), ``~half_span`` (float, 0.18): m, the kinematics
    (``kinematics.GEOMETRY_PARAMS``; the launch file loads config/air2.yaml, as for the simulator).
    ``~stop_speed`` (float, 0.05): rad/s below which a wheel counts as stopped.
    ``~stop_timeout`` (float, 1.0): s after which wheels commanded to 0 count as stopped even if an
    encoder still reads a speed (a wheel spinning off the surface must not block the sequence); 0: never.
    ``~steer_tolerance`` (float, 0.03): rad within which a servo counts as steered.
    ``~resteer_threshold`` (float, 0.05): rad of steering change made while driving.
    ``~imu_time_constant`` (float, 0.5): s, low-pass filter of the IMU's theta_dot.
    ``~wheel_definition``, ``~steering_definition`` (str, config/fuzzy/air2_wheel_speed.yaml,
    config/fuzzy/air2_steering.yaml): the fuzzy definitions, YAML or fuzzylite .fll (QtFuzzyLite).
    ``~gains`` (dict, {}): per mode, ``{wheel: g, steering: g}`` replacing a definition's law gain.
    ``~goal_tolerance`` (float, 0.0): fraction of each commanded component; > 0 enables success once the
    feedback stays within it for ``~settle_time`` (float, 1.0, s). 0: run until preempted.

:Subscribed topics:
    ``odom`` (nav_msgs/Odometry): body velocities from the encoders (the odometry node).
    ``imu`` (sensor_msgs/Imu): angular_velocity.z is theta_dot.
    ``joint_states`` (sensor_msgs/JointState): steering angles and rates, wheel speeds.
:Published topics:
    ``<wheel>_wheel/command``, ``<wheel>_steer/command`` (std_msgs/Float64), wheel = front, rear, left,
    right: wheel speeds (rad/s) and steering angles (rad).
:Action: ``air2_control`` (MotionControl): goal xi_G, feedback xi_R (the active controller's feedback),
    mode, phase and per-wheel set-points, result ``ok``.
"""
import math
import threading

import rospy
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64

from tutorial_controller import params as P
from tutorial_controller.air2 import motion_control as mc
from tutorial_controller.air2.filters import LowPass, SampleClock
from tutorial_controller.air2.kinematics import (GEOMETRY_PARAMS, STEER_COMMAND, STEER_JOINTS, WHEEL_COMMAND,
                                                 WHEEL_JOINTS, WHEELS, CrossKinematics)
from tutorial_controller.air2.sequencer import StopSteerDrive
from tutorial_controller.air2.switcher import STOP, GoalError, Switcher
from tutorial_controller.control_loop import run_control_loop
from tutorial_controller.fast_ros import CONTROLLER_STALL_GUARD, sync_publisher
from tutorial_controller.resources import package_file
from tutorial_controller.restartable_action_server import RestartableSimpleActionServer, time_jump_reason
from tutorial_controller.servo_logic import SettleCheck

ACTION_NAME = 'air2_control'


def _is_file(value):
    import os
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


SERVER_PARAMS = [
    P.Param('rate', 100.0, float, P.positive, 'control rate, Hz'),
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
    P.Param('gains', {}, dict, _is_gains, 'mode -> {wheel, steering} law gains'),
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


def relative_error(goal, feedback, scales):
    """The largest error of a commanded component as a fraction of it (0 when nothing is commanded)."""
    worst = 0.0
    for g, f, scale in zip(goal, feedback, scales):
        if abs(g) > scale:
            worst = max(worst, abs(g - f) / abs(g))
    return worst


class Air2ControlServer(object):
    """The action server; see the module docstring."""

    def __init__(self, settings):
        from tutorial_controller.msg import MotionControlAction, MotionControlFeedback, MotionControlResult
        self._settings = settings
        self._feedback_class, self._result_class = MotionControlFeedback, MotionControlResult
        try:
            self.control = build_control(settings)
        except (ValueError, OSError) as error:
            raise P.ParamError(str(error))
        self._server = RestartableSimpleActionServer(ACTION_NAME, MotionControlAction, auto_start=False)
        self._server.on_time_jump = self._time_jumped
        self._server.register_goal_callback(self._on_goal)
        self._server.register_preempt_callback(self._on_preempt)
        self.lock = self._server.action_server.lock    # held by actionlib around the callbacks
        self._wake = threading.Condition(self.lock)
        self._active = False
        self._shutting_down = False
        self._last_step = None
        self._last_feedback = None     # (ROS time s, mode, phase) of the last feedback sent
        self._settle = SettleCheck(1.0 if settings['goal_tolerance'] > 0 else 0.0, settings['settle_time'])
        self._scales = (settings['linear_threshold'], settings['linear_threshold'], settings['angular_threshold'])

        self._sensor_lock = threading.Lock()   # leaf lock
        self._odometry = self._odometry_at = None
        self._imu_filter = LowPass(settings['imu_time_constant'])
        self._imu_clock = SampleClock()        # the filter's dt: header stamps, else reception times
        self._imu = self._imu_at = None
        self._joints = self._joints_at = None

        # Synchronous (fast_ros.sync_publisher): a queued publisher's last message, the wheels' 0 at
        # shutdown, can be dropped when rospy closes its connections right after the shutdown hooks.
        self._wheel_pubs = [sync_publisher(WHEEL_COMMAND % w, Float64, CONTROLLER_STALL_GUARD) for w in WHEELS]
        self._steer_pubs = [sync_publisher(STEER_COMMAND % w, Float64, CONTROLLER_STALL_GUARD) for w in WHEELS]
        rospy.Subscriber('odom', Odometry, self._on_odometry, queue_size=1, tcp_nodelay=True)
        rospy.Subscriber('imu', Imu, self._on_imu, queue_size=10, tcp_nodelay=True)
        rospy.Subscriber('joint_states', JointState, self._on_joint_states, queue_size=1, tcp_nodelay=True)
        self._thread = threading.Thread(target=self._control_loop, name='air2_control_loop')
        self._thread.daemon = True

    def start(self):
        rospy.on_shutdown(self._on_shutdown)
        self._server.start()
        self._thread.start()
        rospy.loginfo('%s: action %s ready (%.0f Hz, 3 motion controllers x 8 fuzzy controllers)',
                      rospy.get_name(), ACTION_NAME, self._settings['rate'])

    def _on_shutdown(self):
        with self.lock:
            self._shutting_down = True
            if self._active:
                self._finish('abort', 'server shutting down')
            self._wake.notify_all()

    # --- sensors (their own threads; only the leaf lock) ------------------------------------------
    def _on_odometry(self, msg):
        twist = msg.twist.twist
        xi = (twist.linear.x, twist.linear.y, twist.angular.z)
        if not all(math.isfinite(v) for v in xi):
            rospy.logwarn_throttle(5.0, '%s: non-finite odometry %r ignored' % (rospy.get_name(), xi))
            return
        with self._sensor_lock:
            self._odometry, self._odometry_at = xi, rospy.get_rostime()

    def _on_imu(self, msg):
        received = rospy.get_rostime()
        with self._sensor_lock:
            dt = self._imu_clock.step(msg.header.stamp.to_sec(), received.to_sec())
            if dt is None:   # time jumped back: restart the filter
                self._imu_filter.reset()
                dt = 0.0
            value = self._imu_filter.update(msg.angular_velocity.z, dt)
            if value is None:
                rospy.logwarn_throttle(5.0, '%s: non-finite IMU theta_dot ignored' % rospy.get_name())
                return
            self._imu, self._imu_at = value, received

    def _on_joint_states(self, msg):
        try:
            index = {name: i for i, name in enumerate(msg.name)}
            steering = [msg.position[index[n]] for n in STEER_JOINTS]
            rates = [msg.velocity[index[n]] for n in STEER_JOINTS]
            wheels = [msg.velocity[index[n]] for n in WHEEL_JOINTS]
        except (KeyError, IndexError):
            rospy.logwarn_throttle(5.0, '%s: joint_states without the eight AIR-2 joints (positions and '
                                   'velocities) ignored' % rospy.get_name())
            return
        if not all(math.isfinite(v) for v in steering + rates + wheels):
            rospy.logwarn_throttle(5.0, '%s: non-finite joint_states ignored' % rospy.get_name())
            return
        with self._sensor_lock:
            self._joints, self._joints_at = (steering, rates, wheels), rospy.get_rostime()

    def _measurement(self, now):
        """(Measurement, None) or (None, why the sensors are not fit to control with)."""
        with self._sensor_lock:
            readings = (('odom', self._odometry, self._odometry_at), ('imu', self._imu, self._imu_at),
                        ('joint_states', self._joints, self._joints_at))
        timeout = self._settings['sensor_timeout']
        for topic, value, at in readings:
            if at is None:
                return None, 'no %s received yet' % rospy.resolve_name(topic)
            age = (now - at).to_sec()
            if age < 0:
                return None, 'no %s since ROS time jumped back' % rospy.resolve_name(topic)
            if age > timeout:
                return None, '%s silent for %.3f s (~sensor_timeout %.3f s)' % (
                    rospy.resolve_name(topic), age, timeout)
        odometry, imu, (steering, rates, wheels) = (r[1] for r in readings)
        return mc.Measurement(odometry, imu, steering, rates, wheels), None

    # --- goals (actionlib holds self.lock) --------------------------------------------------------
    def _on_preempt(self):
        if self._server.is_new_goal_available():
            return   # _on_goal takes over without stopping the wheels in between
        if self._active:
            self._finish('preempt', 'canceled by a client')

    def _on_goal(self):
        if self._server.is_active() and self._active:
            self._finish('preempt', 'preempted by a new goal', safe=False)
        goal = self._server.accept_new_goal()
        if goal is None:
            return
        self._active = True
        if self._server.is_preempt_requested():
            self._finish('preempt', 'canceled before it started')
            return
        if self._shutting_down:
            self._finish('abort', 'server shutting down')
            return
        try:
            mode = self.control.set_goal(goal.x_dot, goal.y_dot, goal.theta_dot)
        except GoalError as error:
            self._finish('abort', str(error))
            return
        now = rospy.get_rostime()
        measurement, problem = self._measurement(now)
        if problem:
            self._finish('abort', problem)
            return
        self._settle.reset()
        self._last_feedback = None
        rospy.loginfo('%s: goal (%.4f, %.4f, %.4f): %s motion', rospy.get_name(), goal.x_dot, goal.y_dot,
                      goal.theta_dot, mode)
        self._last_step = now
        self._step(now, measurement, 0.0)
        self._wake.notify_all()

    def _finish(self, how, reason, safe=True):
        """Ends the active goal ('succeed', 'abort', 'preempt') with a reason; ``safe`` stops the wheels."""
        result = self._result_class(ok=(how == 'succeed'))
        if how == 'succeed':
            self._server.set_succeeded(result, reason)
            rospy.loginfo('%s: goal succeeded: %s', rospy.get_name(), reason)
        elif how == 'abort':
            self._server.set_aborted(result, reason)
            rospy.logerr('%s: goal aborted: %s', rospy.get_name(), reason)
        else:
            self._server.set_preempted(result, reason)
            rospy.loginfo('%s: goal preempted: %s', rospy.get_name(), reason)
        self._active = False
        if safe:
            self.control.stop()
            for pub in self._wheel_pubs:
                pub.publish(Float64(0.0))

    # --- control ----------------------------------------------------------------------------------
    def _step(self, now, measurement, dt):
        try:
            command = self.control.tick(measurement, dt)
        except Exception as error:   # a broken controller must end the goal, not the control thread
            self._finish('abort', 'controller failed: %s' % error)
            return
        if not all(math.isfinite(v) for v in command.steering + command.wheel_speeds):
            self._finish('abort', 'controller produced a non-finite command %r' % (command,))
            return
        for pub, value in zip(self._steer_pubs, command.steering):
            pub.publish(Float64(value))
        for pub, value in zip(self._wheel_pubs, command.wheel_speeds):
            pub.publish(Float64(value))
        self._publish_feedback(now.to_sec(), command)
        tolerance = self._settings['goal_tolerance']
        if tolerance > 0:
            if command.mode == STOP:
                error = max(abs(w) for w in measurement.wheel_speeds) / self._settings['stop_speed']
            else:
                error = relative_error(self.control.goal, command.feedback, self._scales) / tolerance
            if command.phase == 'driving' and self._settle.settled(error, now.to_sec()):
                self._finish('succeed', 'within %.1f %% of the goal for %.3f s' % (
                    100 * tolerance, self._settings['settle_time']))

    def _publish_feedback(self, now, command):
        rate, last = self._settings['feedback_rate'], self._last_feedback
        if last is not None and rate > 0 and now - last[0] < 1.0 / rate and now >= last[0] \
                and (command.mode, command.phase) == last[1:]:
            return
        self._last_feedback = (now, command.mode, command.phase)
        feedback = self._feedback_class()
        feedback.x_dot, feedback.y_dot, feedback.theta_dot = command.feedback
        feedback.mode, feedback.phase = command.mode, command.phase
        feedback.steering_angles, feedback.wheel_speeds = command.steering, command.wheel_speeds
        self._server.publish_feedback(feedback)

    def _control_step(self):
        now = rospy.get_rostime()
        if now < self._last_step:
            self._time_jumped(now)
            return
        measurement, problem = self._measurement(now)
        if problem:
            self._finish('abort', problem)
            return
        dt = (now - self._last_step).to_sec()
        self._last_step = now
        self._step(now, measurement, dt)

    def _time_jumped(self, now):
        """ROS time moved backwards (a simulator restart): the world the goal was started in is gone.

        The active goal ends ABORTED, the wheels get 0 and the control state starts afresh (wheels driving
        while the new world's servos re-steer would slip); readings from before the jump are dropped; the
        goals stamped before it are forgotten so that new ones are taken.
        """
        with self.lock:
            rospy.logwarn('%s: ROS time moved backwards to %.3f s', rospy.get_name(), now.to_sec())
            with self._sensor_lock:
                if self._odometry_at is not None and self._odometry_at > now:
                    self._odometry = self._odometry_at = None
                if self._joints_at is not None and self._joints_at > now:
                    self._joints = self._joints_at = None
                if self._imu_at is not None and self._imu_at > now:
                    self._imu = self._imu_at = None
                    self._imu_filter.reset()
                    self._imu_clock.reset()
            if self._active:
                self._finish('abort', time_jump_reason(now))
            else:
                for pub in self._wheel_pubs:
                    pub.publish(Float64(0.0))
            self.control.reset()
            self._server.forget_pre_jump_goals(now)
            self._last_step = now
            self._last_feedback = None

    def _control_loop(self):
        run_control_loop(self.lock, self._wake, self._settings['rate'],
                         active=lambda: self._active, shutting_down=lambda: self._shutting_down,
                         step=self._control_step, time_jumped=self._time_jumped)


def main():
    rospy.init_node('air2_server')
    try:
        settings = P.read_private(SERVER_PARAMS)
        server = Air2ControlServer(settings)
    except P.ParamError as error:
        rospy.logfatal('%s: %s' % (rospy.get_name(), error))
        raise SystemExit(1)
    server.start()
    rospy.spin()
