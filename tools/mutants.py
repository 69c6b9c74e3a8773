#!/usr/bin/env python3
"""The mutation check (`make mutants`; not part of `make test`): does the suite fail where the code is wrong?

Each mutant is a small, plausible bug in the runtime code (or its shipped config), written as an exact
search/replace patch. For each one this tool applies the patch to a scratch copy of the checkout, runs only
the tests that should catch it (unit test files first, then rostests; it stops at the first that fails)
and prints a table: mutant, tests run, killed or survived, seconds; then ``mutants: K/N killed``.

A patch whose search text does not occur exactly once in its file is reported **stale** (the code moved
on: rewrite the mutant), never counted as killed. Before the mutants, the same tests run once unmutated
(the baseline): a test that fails without a mutant would "kill" every mutant for nothing.

The scratch copy is ``output/mutants/checkout``: the checkout's files (tracked and untracked, not the
ignored ones) with its own catkin workspace ``.ws`` (``tools/build.sh`` links a workspace to the entries
of *its* checkout, so the scratch copy needs its own); the venv is reused (``VENV``, default the
checkout's ``.venv``).

    python3 tools/mutants.py                 # all mutants
    python3 tools/mutants.py pid-kp-sign ... # some, by name
    python3 tools/mutants.py --list          # names and the tests each one runs
    python3 tools/mutants.py --no-baseline   # skip the unmutated run
Exit status 0 only when every mutant selected was killed.
"""
import argparse
import os
import shutil
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRATCH = os.path.join(ROOT, 'output', 'mutants', 'checkout')
TEST_TIMEOUT = 900   # s per test run: a mutant that hangs a test is killed by the test's own time limit first


class Mutant(object):
    def __init__(self, name, path, old, new, tests, why):
        self.name, self.path, self.old, self.new, self.why = name, path, old, new, why
        self.tests = list(tests)   # 'test/unit/x.py' (pytest) or 'name.test' (rostest), in the order run


SRC = 'src/tutorial_controller/'
MUTANTS = [
    # --- pure cores ------------------------------------------------------------------------------
    Mutant('pid-kp-sign', SRC + 'pid.py',
           'return self.kp * error + self.ki * err_sum + self.kd * derivative',
           'return -self.kp * error + self.ki * err_sum + self.kd * derivative',
           ['test/unit/test_pid.py'], 'the proportional gain acts the wrong way'),
    Mutant('pid-no-integral', SRC + 'pid.py',
           'return self.kp * error + self.ki * err_sum + self.kd * derivative',
           'return self.kp * error + self.kd * derivative',
           ['test/unit/test_pid.py', 'pid_integral.test'], 'a dead integral term'),
    Mutant('servo-control-no-dt', SRC + 'servo/control.py',
           'command = self.law.update(setpoint, position, dt)',
           'command = self.law.update(setpoint, position, 0.0)',
           ['pid_integral.test'], 'the servo control hands the law no time step: it never integrates'),
    Mutant('pid-integral-clamp-removed', SRC + 'pid.py',
           "        if self.anti_windup == 'clamp':\n            err_sum = clamp(err_sum, self.output_min, self.output_max)\n",
           '',
           ['test/unit/test_pid.py'], "the chapter's clamp of errSum removed (windup)"),
    Mutant('pid-derivative-on-error-always', SRC + 'pid.py',
           "if self.derivative_on == 'error':",
           'if True:',
           ['test/unit/test_pid.py'], 'derivative on error even when derivative_on is measurement'),
    Mutant('pid-integral-without-dt', SRC + 'pid.py',
           'err_sum = self.err_sum + error * dt',
           'err_sum = self.err_sum + error',
           ['test/unit/test_pid.py'], 'the integral sums errors, not error x dt'),
    Mutant('pid-gain-change-into-the-integral', SRC + 'pid.py',
           '        self.transfer = 0.0 if held is None else held - self._terms(error, self.err_sum, self.derivative)\n',
           '        self.transfer = 0.0\n'
           '        if held is not None and ki > 0:\n'
           '            self.err_sum = (held - self._terms(error, 0.0, self.derivative)) / ki\n'
           "            if self.anti_windup == 'clamp':\n"
           '                self.err_sum = clamp(self.err_sum, self.output_min, self.output_max)\n',
           ['test/unit/test_pid.py', 'pid_gain_transfer.test'],
           'a gain change absorbed into the integral: it holds an offset that the slow integral unwinds'),
    Mutant('fuzzy-rule-consequent-swapped', 'config/fuzzy/servo.yaml',
           '  - [N, P, Z]\n',
           '  - [N, P, NS]\n',
           ['test/unit/test_fuzzy_engine.py'], "a rule of the chapter's Table 1 with another consequent"),
    Mutant('fuzzy-breakpoint-moved', 'config/fuzzy/servo.yaml',
           '  - name: e\n    range: [-7, 7]\n    terms:\n      N: [trapezoid, -7, -7, -1.75, 0]',
           '  - name: e\n    range: [-7, 7]\n    terms:\n      N: [trapezoid, -7, -7, -1.5, 0]',
           ['test/unit/test_fuzzy_engine.py'], "a membership breakpoint of e's N term moved"),
    Mutant('fuzzy-shoulder-end-zero', SRC + 'fuzzy/terms/basic.py',
           "at_most('x', 'c'), less('x', 'd'))",
           "less('x', 'c'), less('x', 'd'))",
           ['test/unit/test_fuzzy_engine.py'], 'a shoulder term is 0 at its range end (fuzzylite: 1)'),
    Mutant('fuzzy-out-of-range-clamped', SRC + 'fuzzy/codegen.py',
           "        for index, variable in enumerate(self.engine.inputs):\n            if variable.lock_range:",
           "        for index, variable in enumerate(self.engine.inputs):\n            if True:",
           ['test/unit/test_fuzzy_engine.py'], 'out-of-range inputs clamped instead of firing nothing'),
    Mutant('fuzzy-law-keeps-previous-output', SRC + 'fuzzy/law.py',
           '            self.controller.reset()   # lock-previous values belong to the last goal\n',
           '            pass\n',
           ['test/unit/test_fuzzy_law.py'], "a new goal's engine still holds the last goal's lock-previous output"),
    Mutant('fuzzy-last-in-rule-order', SRC + 'fuzzy/codegen.py',
           "for rule in (block.rules if name == 'First' else block.rules[::-1]):",
           "for rule in block.rules:",
           ['test/unit/test_fll_regressions.py'], 'activation Last fires the first rules, not the last'),
    Mutant('fuzzy-highest-ties-in-rule-order', SRC + 'fuzzy/activation.py',
           "    heap = []\n    for item in degrees:\n",
           "    return sorted(degrees, key=lambda item: -item[1] if highest else item[1])[:max(count, 0)]\n"
           "    heap = []\n    for item in degrees:\n",
           ['test/unit/test_fll_regressions.py'], "Highest and Lowest break ties in rule order, not as fuzzylite's heap"),
    Mutant('fuzzy-law-increment-sign', SRC + 'fuzzy/law.py',
           'self.u = min(max(self.u + out * self.gain, self.output_min), self.output_max)',
           'self.u = min(max(self.u - out * self.gain, self.output_min), self.output_max)',
           ['test/unit/test_fuzzy_law.py'], 'the incremental law integrates the wrong way'),
    Mutant('settle-immediately', SRC + 'control/settle.py',
           'return now - self.inside_since >= self.settle_time',
           'return True',
           ['test/unit/test_servo_server_logic.py'], 'success as soon as the error enters the band'),
    Mutant('servo-goal-limits-removed', SRC + 'servo/control.py',
           'if not low <= setpoint <= high:',
           'if False:',
           ['test/unit/test_servo_server_logic.py'], 'goals outside ~position_limits accepted'),
    Mutant('air2-speed-limit-removed', SRC + 'air2/switcher.py',
           'if speed > self.max_linear_speed:',
           'if False:',
           ['test/unit/test_air2_switcher.py'], 'AIR-2 goals beyond max_linear_speed accepted'),
    Mutant('switcher-xdot-thetadot-linear', SRC + 'air2/switcher.py',
           '        if moving and turning:\n            return FREE\n',
           '',
           ['test/unit/test_air2_switcher.py'], 'x_dot + theta_dot gets the linear controller, not free'),
    Mutant('sequencer-drives-before-steered', SRC + 'air2/sequencer.py',
           'return all(abs(a - t) <= self.steer_tolerance',
           'return any(abs(a - t) <= self.steer_tolerance',
           ['test/unit/test_air2_sequencer.py'], 'driving once one wheel, not all four, is steered'),
    Mutant('sequencer-command-not-checked', SRC + 'air2/sequencer.py',
           '(commanded_steering is None or self._steered(commanded_steering))',
           'True',
           ['test/unit/test_air2_sequencer.py', 'test/unit/test_air2_motion_control.py'],
           'a servo passing through its angle, its command wound up beyond it, counts as steered: the wheels '
           'drive and it overshoots'),
    Mutant('kinematics-steering-sign', SRC + 'air2/kinematics.py',
           'math.atan2(vy, vx), speed, None if current_steering is None else current[i])',
           'math.atan2(-vy, vx), speed, None if current_steering is None else current[i])',
           ['test/unit/test_air2_kinematics.py'], 'the inverse kinematics steer the mirrored way'),
    Mutant('reading-age-uncapped', SRC + 'control/readings.py',
           'silence[key] = (count, min(age, max_gap))',
           'silence[key] = (count, age)',
           ['test/unit/test_control_timing.py'], 'a process that was not scheduled counts its pause as silence'),
    Mutant('clock-read-before-readings', SRC + 'control/readings.py',
           "            silence = self._silence[0] if self._silence is not None else {}\n"
           "        clock_now = clock() if clock is not None else None\n",
           "            silence = self._silence[0] if self._silence is not None else {}\n"
           "        clock_now = clock() if clock is not None else None\n"
           "        snapshot = [(s, self._values[s.key], self._at[s.key], self._wall_at[s.key]) for s in self._sensors]\n",
           ['test/unit/test_readings.py'], 'the readings taken after the clock: a fresh one looks pre-jump'),
    Mutant('reading-age-not-wall-bounded', SRC + 'control/readings.py',
           'if pace is not None and age > 0:',
           'if False:',
           ['test/unit/test_readings.py'], "a reading seen late by this process's ROS time looks stale"),
    Mutant('dashboard-batch-not-timed-back', SRC + 'dashboard/frames.py',
           'times = [arrival - (n - 1 - i) * self.period for i in range(n)]',
           'times = [arrival] * n',
           ['test/unit/test_dashboard_frames.py'], "a batch's samples all get its arrival time"),
    Mutant('dashboard-any-token-admitted', SRC + 'dashboard/access.py',
           'right |= hmac.compare_digest(', 'right |= True or hmac.compare_digest(',
           ['test/unit/test_dashboard_access.py', 'test/unit/test_dashboard_server.py'],
           'bound wider than loopback, a wrong token opens the dashboard'),
    Mutant('dashboard-socket-unguarded', SRC + 'ros1/dashboard/node.py',
           'class Socket(Admitted, tornado.websocket.WebSocketHandler):',
           'class Socket(tornado.websocket.WebSocketHandler):',
           ['test/unit/test_dashboard_server.py', 'dashboard_air2.test'],
           'the WebSocket that drives the robot opens without the token'),
    Mutant('sensor-timeout-ignored', SRC + 'control/readings.py',
           '            if age > timeout:\n',
           '            if False:\n',
           ['test/unit/test_readings.py', 'pid_encoder_timeout.test'], 'a silent sensor never aborts a goal'),
    # --- the goal lifecycle (control/lifecycle.py) and its rospy adapter ------------------------------
    Mutant('safe-command-skipped-on-cancel', SRC + 'control/lifecycle.py',
           "            return self._end(Outcome.CANCELED, 'canceled by a client')",
           "            active, self.active = self.active, None\n"
           "            return [End(active.handle, Outcome.CANCELED, 'canceled by a client')]",
           ['test/unit/test_lifecycle.py', 'pid_preempt.test', 'fuzzy_preempt.test'],
           'a cancel leaves the last command in force'),
    Mutant('safe-command-skipped-on-sensor-timeout', SRC + 'control/lifecycle.py',
           "        measurement, problem = self.controller.measure(now_ns / 1e9)\n        if problem:\n"
           "            return self._end(Outcome.ABORTED, problem)\n        dt =",
           "        measurement, problem = self.controller.measure(now_ns / 1e9)\n        if problem:\n"
           "            active, self.active = self.active, None\n"
           "            return [End(active.handle, Outcome.ABORTED, problem)]\n        dt =",
           ['test/unit/test_lifecycle.py', 'pid_encoder_timeout.test'], 'an encoder timeout aborts but leaves the servo driven'),
    Mutant('time-jump-handling-removed', SRC + 'control/lifecycle.py',
           "    def clock_jumped(self, now_ns):\n",
           "    def clock_jumped(self, now_ns):\n        return []\n",
           ['pid_time_jump.test'], 'a simulator restart neither ends the goal nor lets new goals in'),
    Mutant('jump-keeps-old-readings', SRC + 'control/lifecycle.py',
           "        self._readings.drop_after(now_ns / 1e9)\n",
           "",
           ['test/unit/test_lifecycle.py', 'pid_restart_before_reading.test'],
           "a jump back keeps the old world's readings: a goal sent before the new simulator's first reading "
           "starts from the old world's position"),
    Mutant('new-world-not-started-afresh', SRC + 'control/lifecycle.py',
           "self.controller.starting(new.goal, measurement, self._restarted)",
           "self.controller.starting(new.goal, measurement, False)",
           ['test/unit/test_lifecycle.py'], "the first goal after a restart keeps the old world's integral"),
    Mutant('flood-takes-every-goal-at-once', SRC + 'control/lifecycle.py',
           "        return self.active is None or self._taken_ns is None or not 0 <= now_ns - self._taken_ns < self.period_ns",
           "        return True",
           ['test/unit/test_lifecycle.py'], 'under a goal flood every goal is taken at once, off the step grid'),
    Mutant('dt-from-wall-time', SRC + 'control/lifecycle.py',
           '        dt = (now_ns - self._last_step_ns) / 1e9\n',
           '        import time\n        wall = time.monotonic()\n'
           '        dt = wall - getattr(self, "_wall_step", wall)\n        self._wall_step = wall\n',
           ['pid_convergence.test'], 'the control step measures dt on the wall clock, not ROS time'),
    Mutant('lifecycle-imports-rospy', SRC + 'control/lifecycle.py',
           "import collections\nimport enum\n",
           "import collections\nimport enum\n\nimport rospy  # noqa: F401\n",
           ['test/unit/test_architecture.py'], 'the pure lifecycle reaches into rospy'),
    Mutant('private-attribute-outside-the-switch', SRC + 'ros1/servo/server.py',
           "        self.controller.readings.put('position', position, ros_time_s())",
           "        self.controller.readings.put('position', position, rospy.rostime._set_rostime and ros_time_s())",
           ['test/unit/test_tuning_internals.py'], 'a private rospy attribute used outside ros1/tuning/'),
    Mutant('tuning-ignores-the-switch', SRC + 'ros1/tuning/switch.py',
           "        return self.enabled and name not in self._off",
           "        return name not in self._off",
           ['test/unit/test_tuning_internals.py'], '~transport_tuning false still reaches into rospy'),
    Mutant('clock-mark-lowered-under-a-waiting-read', SRC + 'control/step_waiter.py',
           "            self._due = due_ns\n",
           "            self._due = due_ns\n"
           "            if getattr(self, '_batching', None) is not None and self._batching.on \\\n"
           "                    and self._jumps.latest_ns is not None:\n"
           "                self._set_mark(self._jumps.latest_ns)\n",
           ['step_clock_wake.test'], "the control thread lowers /clock's mark under the receive thread's "
           'waiting read: a wake-up a tick early comes 9 ticks late'),
    Mutant('status-wake-up-off-the-step-grid', SRC + 'control/timing.py',
           '        return self.due_ns if self.due_ns is not None else status_due_ns\n',
           '        if self.due_ns is None or status_due_ns is None:\n'
           '            return self.due_ns if self.due_ns is not None else status_due_ns\n'
           '        return min(self.due_ns, status_due_ns)\n',
           ['test/unit/test_control_timing.py'], 'the status heartbeat wakes the control thread off the step '
           'grid: the next step a period late'),
    Mutant('status-tracker-cycle-kept', SRC + 'ros1/tuning/actions.py',
           '                    tracker.handle_tracker = None',
           '                    pass',
           ['action_goals_freed.test'], 'finished goals wait for a full GC (their tracker-deleter cycle)'),
    # --- nothing waits on the terminal ---------------------------------------------------------------
    Mutant('client-line-in-actionlib-thread', SRC + 'ros1/goal_client.py',
           "    def _on_active(self):\n        self._lines.active()\n",
           "    def _on_active(self):\n        rospy.loginfo('Goal just went active...')\n",
           ['terminal_stopped.test'], "the client's active line written in actionlib's status thread: a stopped "
           'terminal holds it, and the transitions of the goals sent meanwhile are missed'),
    Mutant('sim-warning-in-the-loop', SRC + 'ros1/simulator.py',
           "    def warn(self, text):\n        self._lines.put(rospy.logwarn, text)\n",
           "    def warn(self, text):\n        rospy.logwarn(text)\n",
           ['terminal_stopped.test'], "the simulator's loop writes its warnings itself: a stopped terminal stops "
           'the physics and /clock'),
    Mutant('log-budget-clock-back-ignored', SRC + 'control/log_lines.py',
           'if last is None or now - last >= self.period or now < last:',
           'if last is None or now - last >= self.period:',
           ['test/unit/test_control_timing.py'], 'after a simulator restart the feedback line waits for the old '
           'ROS time to come again'),
    # --- ROS 2 (test/ros2/ under tools/ros2_env.sh) ---------------------------------------------------
    Mutant('ros2-bad-goal-accepted', SRC + 'ros2/control_server.py',
           "        if problem:\n            self._lines.line('rejected', True,",
           "        if False:\n            self._lines.line('rejected', True,",
           ['test/ros2/test_servo_server.py'], 'the rclpy goal callback accepts a goal its controller refuses'),
    Mutant('ros2-action-services-shallow', SRC + 'ros2/control_server.py',
           "cancel_callback=self._on_cancel, **qos.action_server_qos())",
           "cancel_callback=self._on_cancel)",
           ['test/ros2/test_goal_storm.py'], "the action server's services at rclpy's default depth: a goal storm "
           'loses requests and answers'),
    Mutant('ros2-preempted-canceled', SRC + 'ros2/control_server.py',
           "            elif outcome is Outcome.CANCELED and handle.is_cancel_requested:\n                handle.canceled()\n"
           "            else:",
           "            elif outcome is Outcome.CANCELED and handle.is_cancel_requested:\n                handle.canceled()\n"
           "            elif outcome is Outcome.PREEMPTED:\n                handle.succeed()\n            else:",
           ['test/ros2/test_fuzzy_server.py'], 'a goal preempted by a newer one ends SUCCEEDED, not ABORTED'),
    Mutant('ros2-clock-jump-missed', SRC + 'control/pulled_waiter.py',
           "            if self._jumps.observe(now):\n                self._jump = now\n",
           "            self._jumps.observe(now)\n",
           ['test/unit/test_pulled_waiter.py', 'test/ros2/test_servo_restart.py'],
           'the pulled /clock waiter misses a jump back: a simulator restart does not end the goal'),
    Mutant('ros2-clock-lateness-ignored', SRC + 'control/pulled_waiter.py',
           'self._lateness_s = max(late, self._lateness_s * LATENESS_DECAY)',
           'self._lateness_s = 0.0',
           ['test/unit/test_pulled_waiter.py'], 'a machine that wakes sleepers late makes every step late'),
    Mutant('ros2-clock-wake-lost', SRC + 'ros2/clock_feed.py',
           "    def trigger(self):\n        self._guard.trigger()\n",
           "    def trigger(self):\n        pass\n",
           ['test/ros2/test_servo_server.py'], "a wake-up (a goal, a cancel) does not interrupt the control thread's "
           '/clock wait on the tuned path'),
    Mutant('ros2-client-stale-setpoint', SRC + 'ros2/goal_client.py',
           "        if self._waiting is not None:   # a newer set-point came meanwhile: it preempts this goal\n",
           "        if False:\n",
           ['test/ros2/test_goal_storm.py'], "the chapter's client drops the set-point that came while a request "
           'was in flight: the burst ends on an older one'),
    Mutant('ros2-request-off-executor', SRC + 'ros2/goal_client.py',
           "    executor.create_task(ask)\n",
           "    ask()\n",
           ['test/ros2/test_goal_client.py'], "a program's goal, cancel and result requests made on its own thread: "
           'on rclpy 7.1 an answer taken before the request is registered is dropped and the wait never ends'),
    Mutant('ros2-spinner-dies-on-callback-error', SRC + 'ros2/node.py',
           "                self._logger.error('a callback raised",
           "                raise\n                self._logger.error('a callback raised",
           ['test/ros2/test_spinner.py'], "a callback that raises ends the node's executor thread: the node "
           'answers nothing more while its process runs on'),
    Mutant('ros2-param-unchecked', SRC + 'ros2/params.py',
           "        values[spec.name] = spec.convert(_plain(value))\n",
           "        values[spec.name] = _plain(value)\n",
           ['test/ros2/test_bad_parameters.py'], "a node's parameters taken as given, not judged by their specs "
           "(command_mode 'sideways' runs)"),
    Mutant('ros2-sensor-reader-reliable', SRC + 'ros2/qos.py',
           "    return QoSProfile(depth=depth, reliability=ReliabilityPolicy.BEST_EFFORT)",
           "    return QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE)",
           ['test/ros2/test_sensor_qos.py'], "the servers' sensor readers reliable: a best-effort (sensor-data) "
           'publisher never connects'),
]


def run(cmd, env=None, cwd=None, timeout=TEST_TIMEOUT, log=None):
    """Return code of ``cmd``; its output goes to ``log`` (a path) or nowhere."""
    with open(log or os.devnull, 'w') as out:
        try:
            return subprocess.run(cmd, cwd=cwd, env=env, stdout=out, stderr=subprocess.STDOUT,
                                  timeout=timeout).returncode
        except subprocess.TimeoutExpired:
            out.write('\n[mutants] timed out after %d s\n' % timeout)
            return -1


def checkout_files():
    listed = subprocess.run(['git', 'ls-files', '-z', '--cached', '--others', '--exclude-standard'], cwd=ROOT,
                            check=True, stdout=subprocess.PIPE).stdout.decode()
    return [p for p in listed.split('\0') if p and os.path.isfile(os.path.join(ROOT, p))]


def make_scratch(env):
    """A fresh copy of the checkout's files in SCRATCH, built into SCRATCH/.ws."""
    if os.path.isdir(SCRATCH):
        for entry in os.listdir(SCRATCH):   # keep .ws: catkin_make only redoes what changed
            if entry != '.ws':
                path = os.path.join(SCRATCH, entry)
                shutil.rmtree(path) if os.path.isdir(path) and not os.path.islink(path) else os.remove(path)
    for rel in checkout_files():
        target = os.path.join(SCRATCH, rel)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copy2(os.path.join(ROOT, rel), target)
    log = os.path.join(os.path.dirname(SCRATCH), 'build.log')
    if run(['bash', os.path.join(SCRATCH, 'tools', 'build.sh')], env=env, log=log) != 0:
        sys.exit('mutants: the scratch workspace did not build (log: %s)' % log)


def run_tests(tests, env, log_dir, label):
    """Runs ``tests`` in order, stopping at the first failure. Returns (failed test or None, tests run)."""
    ran = []
    for test in tests:
        ran.append(test)
        log = os.path.join(log_dir, '%s.%s.log' % (label, os.path.basename(test)))
        if test.endswith('.test'):
            rc = run(['bash', os.path.join(SCRATCH, 'tools', 'run_tests.sh'), test], env=env, log=log)
        elif test.startswith('test/ros2/'):   # the checkout's ROS 2 venv and interfaces (no sources in them)
            distro = os.environ.get('ROS2_DISTRO', 'jazzy')
            ros2_env = dict(env, ROS2_VENV=os.environ.get('ROS2_VENV', os.path.join(ROOT, '.venv-ros2-' + distro)),
                            ROS2_WS=os.environ.get('ROS2_WS', os.path.join(ROOT, '.ws-ros2-' + distro)))
            rc = run([os.path.join(SCRATCH, 'tools', 'ros2_env.sh'), 'python', '-m', 'pytest', '-x', '-q',
                      '-p', 'no:cacheprovider', os.path.join(SCRATCH, test)], env=ros2_env, cwd=SCRATCH, log=log)
            if rc == 5:
                sys.exit('mutants: %s collected no tests (log: %s)' % (test, log))
        else:
            rc = run([os.path.join(SCRATCH, 'tools', 'env.sh'), 'python', '-m', 'pytest', '-x', '-q',
                      '-p', 'no:cacheprovider', os.path.join(SCRATCH, test)], env=env, cwd=SCRATCH, log=log)
            if rc == 5:
                sys.exit('mutants: %s collected no tests (log: %s)' % (test, log))
        if rc != 0:
            return test, ran
    return None, ran


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('names', nargs='*', help='mutants to run (default: all)')
    parser.add_argument('--list', action='store_true', help='list the mutants and exit')
    parser.add_argument('--no-baseline', action='store_true', help='skip the unmutated run of the tests')
    args = parser.parse_args(argv)
    known = {m.name: m for m in MUTANTS}
    unknown = [n for n in args.names if n not in known]
    if unknown:
        parser.error('unknown mutants: %s' % ', '.join(unknown))
    selected = [known[n] for n in args.names] if args.names else MUTANTS
    if args.list:
        for m in selected:
            print('%-40s %-32s %s\n%40s %s' % (m.name, m.path.replace(SRC, ''), m.why, '', ', '.join(m.tests)))
        return 0

    env = dict(os.environ, WS=os.path.join(SCRATCH, '.ws'), VENV=os.environ.get('VENV', os.path.join(ROOT, '.venv')),
               TEST_OUTPUT=os.path.join(SCRATCH, 'output', 'test'))
    log_dir = os.path.join(os.path.dirname(SCRATCH), 'logs')
    print('mutants: scratch copy %s (venv %s)' % (SCRATCH, env['VENV']), flush=True)
    make_scratch(env)
    shutil.rmtree(log_dir, ignore_errors=True)
    os.makedirs(log_dir)

    if not args.no_baseline:
        tests = []
        for m in selected:
            tests += [t for t in m.tests if t not in tests]
        tests.sort(key=lambda t: t.endswith('.test'))   # unit tests first
        start = time.monotonic()
        failed, _ = run_tests(tests, env, log_dir, 'baseline')
        if failed:
            sys.exit('mutants: %s fails WITHOUT a mutant: fix it first (log in %s)' % (failed, log_dir))
        print('baseline: %d test files pass unmutated (%.0f s)' % (len(tests), time.monotonic() - start), flush=True)

    rows = []
    header = '%-40s %-58s %-9s %7s' % ('mutant', 'tests run', 'result', 'seconds')
    print(header + '\n' + '-' * len(header), flush=True)
    for m in selected:
        path = os.path.join(SCRATCH, m.path)
        with open(path) as f:
            original = f.read()
        start = time.monotonic()
        count = original.count(m.old)
        if count != 1:
            result, ran = 'stale', ['(search text found %d times)' % count]
        else:
            try:
                with open(path, 'w') as f:
                    f.write(original.replace(m.old, m.new))
                failed, ran = run_tests(m.tests, env, log_dir, m.name)
            finally:
                with open(path, 'w') as f:
                    f.write(original)
            result = 'killed' if failed else 'survived'
        rows.append((m, result))
        print('%-40s %-58s %-9s %7.1f' % (m.name, ', '.join(os.path.basename(t) for t in ran), result,
                                          time.monotonic() - start), flush=True)
    killed = sum(1 for _, result in rows if result == 'killed')
    for m, result in rows:
        if result != 'killed':
            print('%s %s: %s (%s)' % (result.upper(), m.name, m.why, m.path))
    print('mutants: %d/%d killed' % (killed, len(rows)))
    return 0 if killed == len(rows) else 1


if __name__ == '__main__':
    sys.exit(main())
