"""What the servo rostests share: a probe that records the server's topics and drives it through a real
action client. Deadlines are wall-clock (the test's own patience), the data carries ROS time.
"""
import time

import rospy
from geometry_msgs.msg import Vector3
from std_msgs.msg import Float64

from rostest_support import (STATE_NAMES, TERMINAL, ActionProbe, LogWatch, listening, publishers_send_to_me,
                             wait_until)
from tutorial_controller.lab.servo_experiment import READY_S

__all__ = ['EncoderRelay', 'LogWatch', 'ServoProbe', 'STATE_NAMES', 'TERMINAL', 'goal_id', 'wait_until']


def goal_id(handle):
    return handle.comm_state_machine.action_goal.goal_id.id


class ServoProbe(ActionProbe):
    def __init__(self, action_name='pid_control', action_class=None, goal_class=None):
        if action_class is None:
            from tutorial_controller.msg import TutorialAction, TutorialGoal
            action_class, goal_class = TutorialAction, TutorialGoal
        super(ServoProbe, self).__init__(action_name, action_class)
        self.action_name = action_name
        self.goal_class = goal_class
        self.errors = []     # (ros time s, wall s, setpoint, feedback, error)
        self.commands = []   # (ros time s, wall s, command)
        self.steps = []      # (goal id, server's ROS time s, position): the feedback every control step publishes
        self.results = {}    # goal id -> (status, text, server's ROS time s of the terminal status)
        self.relay_retries = 0   # goals settle_relayed sent again (each one more abort, one more stop)
        self.cmd_pos = rospy.Publisher('/cmd_pos', Float64, queue_size=10)
        # unbounded queues: the counts below must not lose a message while this process is starved
        self._subs = [
            rospy.Subscriber('/control/error', Vector3, self._on_error, queue_size=None, tcp_nodelay=True),
            rospy.Subscriber('/motor/servo', Float64, self._on_command, queue_size=None, tcp_nodelay=True)]
        spec = action_class()
        self._subs += [
            rospy.Subscriber('/%s/feedback' % action_name, type(spec.action_feedback), self._on_feedback,
                             queue_size=None, tcp_nodelay=True),
            rospy.Subscriber('/%s/result' % action_name, type(spec.action_result), self._on_result,
                             queue_size=None, tcp_nodelay=True)]

    def _on_error(self, msg):
        with self.lock:
            self.errors.append((rospy.get_rostime().to_sec(), time.monotonic(), msg.x, msg.y, msg.z))

    def _on_command(self, msg):
        with self.lock:
            self.commands.append((rospy.get_rostime().to_sec(), time.monotonic(), msg.data))

    def _on_feedback(self, msg):
        with self.lock:
            self.steps.append((msg.status.goal_id.id, msg.header.stamp.to_sec(), msg.feedback.position))

    def _on_result(self, msg):
        with self.lock:
            self.results[msg.status.goal_id.id] = (msg.status.status, msg.status.text, msg.header.stamp.to_sec())

    def wait_for_server(self, timeout=30.0):
        """The action server is up and this probe hears its command, error and action topics, as the
        publishers see it (``publishers_send_to_me``)."""
        return (wait_until(lambda: self.client.wait_for_server(rospy.Duration(0.05)), timeout)
                and wait_until(lambda: all(s.get_num_connections() > 0 for s in self._subs), timeout)
                and wait_until(lambda: all(publishers_send_to_me(s.resolved_name) for s in self._subs), timeout,
                               poll=0.05))

    def ended_at(self, handle, timeout=10.0):
        """The server's ROS time (s) of the goal's terminal status (its result's stamp), or None."""
        key = goal_id(handle)
        wait_until(lambda: key in self.results, timeout)
        with self.lock:
            return self.results[key][2] if key in self.results else None

    def wait_quiet(self, since, quiet=0.5, still=0.3, timeout=10.0):
        """Waits until ``quiet`` s of ROS time have passed since the server's stamp ``since`` and nothing
        more has arrived for ``still`` wall s (what the server sent is in, not in flight)."""
        if not wait_until(lambda: rospy.get_rostime().to_sec() >= since + quiet, timeout):
            return False
        deadline = time.monotonic() + timeout

        def counts():
            with self.lock:
                return len(self.commands), len(self.errors), len(self.steps)
        last, last_change = counts(), time.monotonic()
        while time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(0.02)
            now = counts()
            if now != last:
                last, last_change = now, time.monotonic()
            elif time.monotonic() - last_change >= still:
                return True
        return False

    def steps_after(self, since):
        """Control steps the server stamped after ``since`` (its ROS time s)."""
        with self.lock:
            return [s for s in self.steps if s[1] > since]

    def safe_commands(self):
        """Commands beyond the control steps' own: every step publishes one command and one error, every
        goal end that leaves the servo safe one more command. Exact once the topics are quiet."""
        with self.lock:
            return len(self.commands) - len(self.errors)

    def wait_for_encoder(self, timeout=30.0):
        """True once the encoder talks and the server listens to it (hearing it here does not mean the
        server has: on a loaded machine a first goal can be ABORTED "no reading yet", rightly), plus READY_S
        of simulated time for the server's first readings."""
        from sensor_msgs.msg import JointState
        try:
            rospy.wait_for_message('/sensor/encoder/servo', JointState, timeout)
        except rospy.ROSException:
            return False
        status = '/%s/status' % self.action_name
        if not wait_until(lambda: listening('/sensor/encoder/servo', status), timeout, poll=0.1):
            return False
        ready = rospy.get_rostime().to_sec() + READY_S
        return wait_until(lambda: rospy.get_rostime().to_sec() >= ready, timeout)

    def send(self, position):
        goal = self.goal_class()
        goal.position = position
        return self._send_goal(goal)

    def samples_since(self, wall):
        with self.lock:
            return [s for s in self.errors if s[1] >= wall]

    def commands_since(self, wall):
        with self.lock:
            return [c for c in self.commands if c[1] >= wall]

    def last_error(self):
        with self.lock:
            return self.errors[-1] if self.errors else None

    def wait_settled_near(self, setpoint, tolerance, timeout):
        def near():
            last = self.last_error()
            return last is not None and last[2] == setpoint and abs(last[3] - setpoint) <= tolerance
        return wait_until(near, timeout)

    def settle_relayed(self, relay, setpoint, sensor_timeout, tolerance=0.05, timeout=30.0, attempts=3):
        """(handle, None) once a goal to ``setpoint`` is ACTIVE with the servo within ``tolerance``; or
        (None, why not). The encoder goes through ``relay``, in this process: a goal the server aborts
        "encoder silent" is sent again (at most ``attempts`` times) only if the relay's own record shows it
        passed nothing on for ``sensor_timeout`` / 2 or more (this process starved), i.e. the server was right."""
        import actionlib
        from actionlib_msgs.msg import GoalStatus
        for attempt in range(1, attempts + 1):
            since, since_wall = rospy.get_rostime().to_sec(), time.monotonic()
            handle = self.send(setpoint)
            done = lambda: handle.get_comm_state() == actionlib.CommState.DONE   # noqa: E731
            settled = lambda: (self.status(handle) == GoalStatus.ACTIVE               # noqa: E731
                               and self.wait_settled_near(setpoint, tolerance, 0))
            wait_until(lambda: done() or settled(), timeout)
            if not done() and settled():
                return handle, None
            text, silence = handle.get_goal_status_text(), relay.longest_silence(since, since_wall)
            why = 'goal to %g, attempt %d: %s: %s; the relay passed nothing on for up to %.3f s' % (
                setpoint, attempt, STATE_NAMES.get(self.status(handle)), text, silence)
            if not done() or 'encoder silent for' not in text or silence < sensor_timeout / 2.0:
                return None, why
            print(why + ': the server was right, again')
            self.relay_retries += 1
        return None, why


class EncoderRelay(object):
    """Stands between the simulator's encoder (remapped to /sim/encoder) and the server: passes the
    readings on, stops them (a silent encoder), or sends malformed JointStates in their place."""

    def __init__(self, joint_name='servo_joint'):
        from sensor_msgs.msg import JointState
        self.JointState = JointState
        self.joint_name = joint_name
        self.mode = 'off'
        self.last_sent = None   # ROS time s of the last valid reading passed on
        self.last_any = None    # ... of the last message of any kind
        self.sent = []          # (ROS s, wall s) of every valid reading passed on: the relay's own silences
        self._bad = 0           # which malformed kind 'mixed' sends next
        # synchronous: a reading is out when its time is recorded (no writer thread to fall behind unseen)
        from tutorial_controller.ros1.tuning import Tuning, publisher
        self._pub = publisher(Tuning(True), '/sensor/encoder/servo', JointState)
        rospy.Subscriber('/sim/encoder', JointState, self._on_reading, queue_size=10, tcp_nodelay=True)

    def longest_silence(self, since, since_wall):
        """The longest time (ROS s) this relay passed no valid reading on, between ``since`` (ROS s; wall s
        ``since_wall``) and now: a loaded machine starves this process too, and the server then rightly
        finds the encoder silent. Read on the wall clock too, at the pace ROS time kept meanwhile: a starved
        process's own ROS time can stand still across its silence (its /clock catches up after the readings
        it passes on in a burst), so a short silence on ROS time can be a long one on the wall clock."""
        now, now_wall = rospy.get_rostime().to_sec(), time.monotonic()
        passed = [(t, wall) for t, wall in self.sent if wall > since_wall]
        times = [since] + [t for t, _ in passed] + [now]
        walls = [since_wall] + [wall for _, wall in passed] + [now_wall]
        pace = (now - since) / max(now_wall - since_wall, 1e-9)
        return max(max(b - a for a, b in zip(times, times[1:])),
                   pace * max(b - a for a, b in zip(walls, walls[1:])))

    def pass_readings(self, seconds=READY_S, timeout=30.0):
        """Passes readings on from now; True once they have spanned ``seconds`` of ROS time (the server's
        first readings are in before a goal is sent)."""
        start = rospy.get_rostime().to_sec()
        self.mode = 'pass'
        return wait_until(lambda: self.last_sent is not None and self.last_sent >= start + seconds, timeout)

    def malformed(self, msg):
        value = msg.position[0] if msg.position else 0.0
        J = self.JointState
        return [J(name=[], position=[]), J(name=['other_joint'], position=[value]),
                J(name=[self.joint_name], position=[]), J(name=[self.joint_name], position=[float('nan')]),
                J(name=[self.joint_name], position=[float('inf')])]

    def _on_reading(self, msg):
        mode = self.mode
        if mode == 'malformed':   # every kind, in place of the reading
            bad_ones = self.malformed(msg)
        elif mode == 'mixed':     # one kind per reading, in turn: six messages a reading are more than a
            bad_ones = [self.malformed(msg)[self._bad % 5]]   # loaded 5x run of this relay can pass on
            self._bad += 1
        else:
            bad_ones = []
        for bad in bad_ones:
            bad.header.stamp = msg.header.stamp
            self._pub.publish(bad)
        if mode in ('pass', 'mixed'):
            self._pub.publish(msg)
            self.last_sent = rospy.get_rostime().to_sec()
            self.sent.append((self.last_sent, time.monotonic()))
        if mode != 'off':
            self.last_any = rospy.get_rostime().to_sec()
