"""A servo simulator and a servo server (``ros2.servo.server``) as processes, the probe listening to what they
send (with DDS's send times) and a real rclpy action client driving the server."""
import time

from geometry_msgs.msg import Vector3
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from conftest import ns
from tutorial_controller.ros2.goal_client import cancel_async, result_async

SIM = 'tutorial_controller.ros2.servo.sim_node'
SERVER = 'tutorial_controller.ros2.servo.server'
ACTIONS = {'pid': 'pid_control', 'fuzzy': 'fuzzy_control'}
STATUS = {4: 'SUCCEEDED', 5: 'CANCELED', 6: 'ABORTED'}


class ServoRig(object):
    def __init__(self, nodes, probe, kind='pid', rtf=1.0, sim=(), server=()):
        from rclpy.action import ActionClient
        from tutorial_controller_interfaces import action
        self.probe = probe
        self.action_type = action.Tutorial if kind == 'pid' else action.FuzzyControl
        mode = 'velocity' if kind == 'pid' else 'position'
        self.errors = probe.listen(Vector3, '/control/error')
        self.commands = probe.listen(Float64, '/motor/servo')
        self.encoder = probe.listen(JointState, '/sensor/encoder/servo')
        self.clock = probe.listen(Clock, '/clock')
        from action_msgs.msg import GoalStatusArray
        self.statuses = probe.listen(GoalStatusArray, '/%s/_action/status' % ACTIONS[kind])
        self.sim = nodes(SIM, [('use_sim_time', 'true'), ('real_time_factor', rtf), ('command_mode', mode)]
                         + list(sim))
        self.server = nodes(SERVER, [('use_sim_time', 'true'), ('command_mode', mode)] + list(server), args=[kind])
        self.client = ActionClient(probe.node, self.action_type, ACTIONS[kind])
        probe.wait_for(lambda: self.client.server_is_ready() and len(self.encoder) > 20
                       and self.errors_heard_from_server(), 60, 'the server and the encoder')
        self._warm_up()
        self._baseline = (probe.written('/motor/servo'), probe.written('/control/error'))

    def _warm_up(self, patience=60.0):
        """A goal at the servo's present position until the server steps it, then canceled: the tests begin
        with a server that has its readings (on a busy machine its encoder subscription may match the
        simulator's writer seconds after the probe's did, and a goal before the first reading aborts)."""
        deadline = time.monotonic() + patience
        while True:
            position = round(self.encoder[-1][2].position[0], 3)
            handle = self.send(position)
            assert handle.accepted, 'warm-up goal %r rejected' % position
            ended = result_async(self.probe.node.executor, handle)
            self.probe.wait_for(lambda: ended.done() or self._stepped(position), 30, "the warm-up goal's first step")
            if not ended.done():
                self.cancel(handle)
                assert self.result(handle) == ('CANCELED', False)
                assert self.wait_quiet()
                return
            assert time.monotonic() < deadline, 'the server had no reading for %g s' % patience
            time.sleep(0.2)

    def _stepped(self, setpoint):
        errors = self.heard(self.errors)
        return bool(errors) and errors[-1][2].x == setpoint

    def written_since_ready(self):
        """(commands, errors) the server has sent since the warm-up."""
        return (self.probe.written('/motor/servo') - self._baseline[0],
                self.probe.written('/control/error') - self._baseline[1])

    def errors_heard_from_server(self):
        from rclpy.node import Node   # noqa: F401 (the probe node's graph)
        return self.probe.node.count_publishers('/control/error') > 0 and self.probe.node.count_publishers(
            '/motor/servo') > 0

    def sim_now(self):
        """The latest encoder stamp heard, s."""
        return ns(self.encoder[-1][2].header.stamp) * 1e-9

    def send(self, position, timeout=10.0):
        """The goal handle once the server answered (accepted or not); sent once more if unanswered for
        ``timeout / 2`` wall s (a request DDS lost while the server matched the client)."""
        from tutorial_controller.ros2.goal_client import send_goal
        handle = send_goal(self.client, self.action_type.Goal(position=float(position)), self.probe.node.executor,
                           answer_wait=timeout / 2)
        assert handle is not None, 'no answer to goal %r in two tries of %g s' % (position, timeout / 2)
        return handle

    def result(self, handle, timeout=10.0):
        """(status name, ok) of a goal once it ended."""
        future = result_async(self.probe.node.executor, handle)
        self.probe.wait_for(future.done, timeout, 'the end of a goal')
        response = future.result()
        return STATUS.get(response.status, response.status), response.result.ok

    def cancel(self, handle, timeout=10.0):
        future = cancel_async(self.probe.node.executor, handle)
        self.probe.wait_for(future.done, timeout, 'the cancel response')
        return future.result()

    def ended_at(self, handle, status=6):
        """The server's send time (wall ns) of the first status message showing the goal in ``status``
        (ABORTED by default), or None."""
        key = bytes(handle.goal_id.uuid)
        for sent, _, message in self.heard(self.statuses):
            if any(bytes(s.goal_info.goal_id.uuid) == key and s.status == status for s in message.status_list):
                return sent
        return None

    def heard(self, record):
        with self.probe.lock:
            return list(record)

    def settled_near(self, setpoint, tolerance):
        errors = self.heard(self.errors)
        return bool(errors) and errors[-1][2].x == setpoint and abs(errors[-1][2].y - setpoint) <= tolerance

    def wait_quiet(self, still=0.5, timeout=10.0):
        """Until nothing more of the server's has come for ``still`` wall s."""
        last, since = None, time.monotonic()
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            now = (len(self.commands), len(self.errors))
            if now != last:
                last, since = now, time.monotonic()
            elif time.monotonic() - since >= still:
                return True
            time.sleep(0.02)
        return False
