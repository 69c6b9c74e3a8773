"""AIR-2's server on rclpy (``ros2.air2.server``, action ``air2_control``) with its simulator and odometry on
real Fast DDS, as ROS 1's air2_control_preempt and air2_control_bad_input: judged on the server's own
messages (its feedback, goal status and wheel commands, with DDS's send times, and its log lines). A new
goal preempts the running one, which ends ABORTED (ROS 2: preempted goals abort, nav2's rule), and the new
one runs from a stop, its wheels at 0 until it drives; a cancel ends the goal CANCELED with every wheel
commanded to 0 after its last step; non-finite goals and goals beyond the limits are REJECTED with their
reason while the running goal drives on; the cmd_vel client sends no goal for a Twist off the tangent plane
(linear.z) or not finite, and forwards the good one."""
import time

from action_msgs.msg import GoalStatusArray
from geometry_msgs.msg import Twist
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from tutorial_controller.air2.kinematics import WHEEL_COMMAND, WHEELS
from tutorial_controller.ros2.goal_client import cancel_async, result_async

NS = '/air2'
ACTION = NS + '/air2_control'
STATUS = {2: 'EXECUTING', 4: 'SUCCEEDED', 5: 'CANCELED', 6: 'ABORTED'}
WARM_UP_S = 60.0   # wall s of warm-up goals until the server has every reading
NAN, INF = float('nan'), float('inf')


class Air2Rig(object):
    """The simulator, odometry and server in AIR-2's namespace, on sim time; the probe listening to the
    server's feedback, status and wheel commands and the simulator's joints; an rclpy action client."""

    def __init__(self, nodes, probe, client=False):
        from rclpy.action import ActionClient
        from tutorial_controller_interfaces.action import MotionControl
        self.probe, self.action_type = probe, MotionControl
        self.feedback = probe.listen(MotionControl.Impl.FeedbackMessage, ACTION + '/_action/feedback')
        self.statuses = probe.listen(GoalStatusArray, ACTION + '/_action/status')
        self.wheels = {w: probe.listen(Float64, '%s/%s' % (NS, WHEEL_COMMAND % w)) for w in WHEELS}
        self.joints = probe.listen(JointState, NS + '/joint_states')
        sim_time = [('use_sim_time', 'true')]
        self.sim = nodes('tutorial_controller.ros2.air2.sim_node', sim_time, NS)
        nodes('tutorial_controller.ros2.air2.odometry_node', [], NS)
        self.server = nodes('tutorial_controller.ros2.air2.server', sim_time, NS)
        self.client_node = nodes('tutorial_controller.ros2.air2.client', [], NS) if client else None
        self.client = ActionClient(probe.node, MotionControl, ACTION)
        probe.wait_for(lambda: self.client.server_is_ready() and len(self.joints) > 20, 60, 'the server and the joints')
        self._warm_up()

    def _warm_up(self):
        """A stop goal until the server steps it (its first feedback), then canceled: the tests begin with a
        server that has its readings (a goal before the first reading of every sensor aborts)."""
        deadline = time.monotonic() + WARM_UP_S
        while time.monotonic() < deadline:
            handle = self.send(0.0, 0.0, 0.0)
            assert handle.accepted
            ended = result_async(self.probe.node.executor, handle)
            self.probe.wait_for(lambda: ended.done() or self.feedback_of(handle), 30, "the warm-up goal's first step")
            if not ended.done():
                self.cancel(handle)
                assert self.result(handle) == 'CANCELED'
                return
            time.sleep(0.2)   # its sensors' subscriptions may match the writers seconds after the probe's did
        raise AssertionError('the server had no readings for %g s of warm-up goals' % WARM_UP_S)

    def send(self, x_dot, y_dot, theta_dot):
        from tutorial_controller.ros2.goal_client import send_goal
        handle = send_goal(self.client, self.action_type.Goal(x_dot=x_dot, y_dot=y_dot, theta_dot=theta_dot),
                           self.probe.node.executor, answer_wait=5.0)
        assert handle is not None, 'no answer to goal %r' % ((x_dot, y_dot, theta_dot),)
        return handle

    def result(self, handle, timeout=10.0):
        future = result_async(self.probe.node.executor, handle)
        self.probe.wait_for(future.done, timeout, 'the end of a goal')
        response = future.result()
        assert response.result.ok == (response.status == 4)
        return STATUS.get(response.status, response.status)

    def cancel(self, handle):
        future = cancel_async(self.probe.node.executor, handle)
        self.probe.wait_for(future.done, 10, 'the cancel response')

    def feedback_of(self, handle):
        """(sent wall ns, feedback) of the goal, in the order the server sent them."""
        key = bytes(handle.goal_id.uuid)
        with self.probe.lock:
            return [(sent, m.feedback) for sent, _, m in self.feedback if bytes(m.goal_id.uuid) == key]

    def goal_ids(self):
        """The ids of every goal the server's status messages have listed."""
        with self.probe.lock:
            return {bytes(s.goal_info.goal_id.uuid) for _, _, m in self.statuses for s in m.status_list}

    def feedback_by_id(self, key):
        with self.probe.lock:
            return [m.feedback for _, _, m in self.feedback if bytes(m.goal_id.uuid) == key]

    def phase_reached(self, handle, phase):
        return any(f.phase == phase for _, f in self.feedback_of(handle))

    def ended_at(self, handle, status):
        """The server's send time (wall ns) of the first status message showing the goal in ``status``."""
        key = bytes(handle.goal_id.uuid)
        with self.probe.lock:
            return next((sent for sent, _, m in self.statuses if any(
                bytes(s.goal_info.goal_id.uuid) == key and s.status == status for s in m.status_list)), None)

    def drive(self, goal, seconds=1.0):
        """A goal, once it drives and has driven ``seconds`` more of the server's feedback time."""
        handle = self.send(*goal)
        assert handle.accepted, goal
        self.probe.wait_for(lambda: self.phase_reached(handle, 'driving'), 30, '%r driving' % (goal,))
        self.hold(handle, seconds)
        return handle

    def hold(self, handle, seconds):
        """Until the server has sent ``seconds`` wall s of feedback of the goal in the driving phase."""
        start = next(sent for sent, f in self.feedback_of(handle) if f.phase == 'driving')
        self.probe.wait_for(lambda: self.feedback_of(handle)[-1][0] >= start + seconds * 1e9, 30,
                            '%g s of driving' % seconds)


def test_a_new_goal_preempts_the_running_one_which_ends_aborted(nodes, probe):
    rig = Air2Rig(nodes, probe)
    forward = rig.drive((0.05, 0.0, 0.0))
    sideways = rig.send(0.0, 0.05, 0.0)     # every servo swings a quarter turn
    assert sideways.accepted
    assert rig.result(forward) == 'ABORTED'
    probe.wait_for(lambda: rig.phase_reached(sideways, 'driving'), 30, 'the new goal driving')
    assert rig.feedback_of(sideways)[-1][1].mode == 'linear'
    assert sideways.status == 2     # EXECUTING
    # judged on the server's own send times: the old goal's end, then the new goal's first step (its first
    # feedback) in the same wake-up of the control thread; that step stops the wheels (the servos swing first)
    ended = rig.ended_at(forward, 6)
    first_sent, first = rig.feedback_of(sideways)[0]
    print('AIR-2: preempted goal ended -> first feedback of the new one: %.3f ms; first phase %s'
          % ((first_sent - ended) / 1e6, first.phase))
    assert 0 <= first_sent - ended <= 10000000     # one control period
    assert first.phase in ('stopping', 'steering') and list(first.wheel_speeds) == [0.0] * 4
    # until it drove, every step's wheel set-points were 0
    for _, f in rig.feedback_of(sideways):
        if f.phase == 'driving':
            break
        assert list(f.wheel_speeds) == [0.0] * 4, (f.phase, list(f.wheel_speeds))
    probe.wait_for(lambda: 'preempted by a new goal' in rig.server.output(), 5, 'the preempt line')
    assert 'goal (0.05, 0, 0) preempted by a new goal (0, 0.05, 0)' in rig.server.output()
    rig.cancel(sideways)
    assert rig.result(sideways) == 'CANCELED'


def test_cancel_ends_canceled_with_the_wheels_commanded_to_zero(nodes, probe):
    rig = Air2Rig(nodes, probe)
    handle = rig.drive((0.05, 0.0, 0.0), 1.0)
    assert all(abs(rig.wheels[w][-1][2].data) > 0.5 for w in WHEELS), 'the wheels not rolling before the cancel'
    rig.cancel(handle)
    assert rig.result(handle) == 'CANCELED'
    probe.wait_for(lambda: rig.ended_at(handle, 5), 5, 'the CANCELED status')
    canceled = rig.ended_at(handle, 5)
    last_step = rig.feedback_of(handle)[-1][0]
    for w in WHEELS:
        probe.wait_for(lambda: rig.wheels[w][-1][2].data == 0.0, 5, 'the %s wheel commanded to 0' % w)
        sent, _, command = rig.wheels[w][-1]
        # the safe command went out before the terminal state, and nothing for the wheels after it
        assert sent <= canceled, w
    assert probe.written(ACTION + '/_action/feedback') == len(rig.feedback)   # every feedback heard
    assert last_step < canceled
    probe.wait_for(lambda: 'preempted: canceled by a client' in rig.server.output(), 5, 'the cancel line')


def test_bad_goals_are_rejected_with_their_reason_and_the_running_goal_drives_on(nodes, probe):
    rig = Air2Rig(nodes, probe)
    running = rig.drive((0.05, 0.0, 0.0), 0.5)
    for goal, reason in [((NAN, 0.0, 0.0), 'goal (nan, 0, 0) rejected: goal (nan, 0.0, 0.0) is not finite'),
                         ((0.0, INF, 0.0), 'goal (0, inf, 0) rejected: goal (0.0, inf, 0.0) is not finite'),
                         ((0.0, 0.0, -INF), 'goal (0, 0, -inf) rejected: goal (0.0, 0.0, -inf) is not finite'),
                         ((0.08, 0.08, 0.0), 'exceeds max_linear_speed'),
                         ((0.0, 0.0, 0.5), 'exceeds max_angular_speed')]:
        bad = rig.send(*goal)
        assert not bad.accepted, goal
        probe.wait_for(lambda: reason in rig.server.output(), 10, 'the reason %r in the server log' % reason)
    # the running goal drives on: EXECUTING, and 1 s more of the server's driving feedback
    refused = rig.feedback_of(running)[-1][0]
    probe.wait_for(lambda: rig.feedback_of(running)[-1][0] > refused + 1e9, 30, '1 s more of the running goal')
    assert running.status == 2
    assert all(f.phase == 'driving' and f.mode == 'linear' for sent, f in rig.feedback_of(running) if sent > refused)
    assert 'preempted by a new goal' not in rig.server.output()
    rig.cancel(running)
    assert rig.result(running) == 'CANCELED'


def test_the_cmd_vel_client_sends_no_goal_for_a_bad_twist(nodes, probe):
    rig = Air2Rig(nodes, probe, client=True)
    # a history of 10: the three Twists below go out back to back (a depth-1 writer replaces one not yet delivered)
    cmd_vel = probe.node.create_publisher(Twist, NS + '/cmd_vel', QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
    probe.wait_for(lambda: cmd_vel.get_subscription_count() > 0, 30, 'the client on cmd_vel')
    known = rig.goal_ids()     # the warm-up's
    lifted, bad, good = Twist(), Twist(), Twist()
    lifted.linear.z = 0.01
    bad.linear.x = NAN
    good.linear.y, good.angular.z = 0.03, 0.05
    for twist in (lifted, bad, good):
        cmd_vel.publish(twist)
    probe.wait_for(lambda: 'AIR-2 moves only in its tangent plane: no goal sent' in rig.client_node.output()
                   and 'is not finite: no goal sent' in rig.client_node.output(), 10, "the client's refusals")
    # the good Twist is the one goal the client sent (the server's status lists every goal it got), and the
    # server runs it in free motion
    probe.wait_for(lambda: len(rig.goal_ids() - known) == 1 and rig.feedback_by_id(*(rig.goal_ids() - known)),
                   30, "the client's goal running")
    probe.wait_for(lambda: 'Goal just went active' in rig.client_node.output(), 10, "the client's active line")
    assert len(rig.goal_ids() - known) == 1, rig.goal_ids() - known
    assert rig.feedback_by_id(*(rig.goal_ids() - known))[-1].mode == 'free'
