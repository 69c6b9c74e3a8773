"""Foxglove on ROS 2 (``ros2.launch tutorial foxglove:=true``, node ``ros2.foxglove_bridge``) judged by a
Foxglove WebSocket client spoken from Python (``lab.foxglove_client``): the channel list with its ros2msg
schemas, a /control/error message decoded by its schema (mcap's ROS 2 decoder, as Foxglove decodes it)
matching the server's own, a publish the server's limits refuse (an error status, no goal) and one they
take (the servo goes there), a topic no client may publish on, the gains as parameters judged by their
specs; bound wider than loopback without allow_remote it refuses to start."""
import signal
import socket
import subprocess
import sys

from geometry_msgs.msg import Vector3
from mcap.records import Schema
from mcap_ros2.decoder import DecoderFactory

from tutorial_controller.lab.foxglove_client import FoxgloveClient

LAUNCH = [sys.executable, '-m', 'tutorial_controller.ros2.launch']


def free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def decoder_of(channel):
    schema = Schema(id=1, name=channel['schemaName'], encoding=channel['schemaEncoding'],
                    data=channel['schema'].encode('utf-8'))
    return DecoderFactory().decoder_for(channel['encoding'], schema)


def foreign_to(probe, decoded):
    """The decoded /control/error messages that the probe has not heard from the server."""
    server = {(m.x, m.y, m.z) for _, _, m in probe.messages('/control/error')}
    return [(d.x, d.y, d.z) for d in decoded if (d.x, d.y, d.z) not in server]


def test_a_foxglove_client_sees_the_servo_and_publishes_within_its_limits(probe):
    port = free_port()
    errors = probe.listen(Vector3, '/control/error')
    launch = subprocess.Popen(LAUNCH + ['tutorial', 'foxglove:=true', 'foxglove_port:=%d' % port,
                                        'real_time_factor:=2', 'output:=log'], stderr=subprocess.PIPE, text=True)
    client = None
    try:
        probe.wait_for(lambda: probe.node.count_subscribers('/control/error') >= 2, 60, 'the bridge')
        client = FoxgloveClient('ws://127.0.0.1:%d' % port, timeout=60)
        expected = {'/control/error': 'geometry_msgs/msg/Vector3', '/sensor/encoder/servo': 'sensor_msgs/msg/JointState',
                    '/pid_control/_action/status': 'action_msgs/msg/GoalStatusArray',
                    '/pid_control/_action/feedback': 'tutorial_controller_interfaces/action/Tutorial_FeedbackMessage'}
        client.wait_for(lambda: {c['topic'] for c in client.channels.values()} >= set(expected), what='the channels')
        seen = {c['topic']: c for c in client.channels.values()}
        print('channels: %s' % sorted((t, c['schemaName'], c['schemaEncoding'], c['encoding']) for t, c in seen.items()))
        assert {t: seen[t]['schemaName'] for t in expected} == expected
        assert all((seen[t]['schemaEncoding'], seen[t]['encoding']) == ('ros2msg', 'cdr') for t in expected)
        assert 'clientPublish' in client.server_info['capabilities'] and 'parameters' in client.server_info['capabilities']

        subscription = client.subscribe('/control/error')
        command = client.advertise('/cmd_pos', 'std_msgs/msg/Float64')
        client.publish(command, {'data': 7.0})          # outside ~position_limits [-pi, pi]
        client.wait_for(lambda: any('outside ~position_limits' in s for s in client.statuses), what='the refusal')
        # sent until a goal runs: the chapter's client takes /cmd_pos once the server has answered it, and a
        # message the bridge writes before the client's reader has matched is not delivered
        for _ in range(60):
            client.publish(command, {'data': 0.6})
            try:
                client.wait_for(lambda: client.messages(subscription), timeout=1.0, what='a goal running')
                break
            except TimeoutError:
                continue
        client.wait_for(lambda: len(client.messages(subscription)) > 20,
                        what='/control/error messages')
        decode = decoder_of(seen['/control/error'])
        probe.wait_for(lambda: any(m.x == 0.6 and abs(m.y - 0.6) < 0.05 for _, _, m in probe.messages('/control/error')),
                       90, 'the servo near 0.6')
        client.wait_for(lambda: any(decode(p).x == 0.6 for _, p in client.messages(subscription)), what='the goal 0.6')
        decoded = [decode(payload) for _, payload in client.messages(subscription)]
        # the server's messages, as they were (the probe's executor, on a busy machine, may be a little behind
        # the client's newest); each one the probe did not hear (a writer's sequence number it skipped:
        # matched after the bridge, or too far behind) may account for one the client has
        try:
            probe.wait_for(lambda: not foreign_to(probe, decoded), 10, 'the probe to hear what the client has')
        except AssertionError:
            pass
        foreign = foreign_to(probe, decoded)
        unheard = probe.written('/control/error') - len(probe.messages('/control/error'))
        assert len(foreign) <= unheard, 'the client decoded %d messages the server did not send (%d unheard): %r' % (
            len(foreign), unheard, foreign[:5])
        assert not any(m.x == 7.0 for _, _, m in errors), 'the refused set-point reached the server'
        print('a /control/error as the client decoded it: x %.4f, y %.4f, z %.4f' % (decoded[-1].x, decoded[-1].y, decoded[-1].z))

        client.advertise('/motor/servo', 'std_msgs/msg/Float64')
        client.wait_for(lambda: any('may publish only on /cmd_pos' in s for s in client.statuses), what='that refusal')

        client.get_parameters(['kp', 'ki', 'kd'])
        client.wait_for(lambda: client.parameters.get('kp') == 1.5, what='the gains')
        client.set_parameters({'kp': -1.0}, 'bad')
        client.wait_for(lambda: any('~kp = -1.0' in s for s in client.statuses), what='the gain refusal')
        client.set_parameters({'kp': 2.0}, 'good')
        client.wait_for(lambda: client.parameters.get('kp') == 2.0, what='kp 2.0')
        print('statuses: %s' % client.statuses)
    finally:
        if client is not None:
            client.close()
        launch.send_signal(signal.SIGINT)
        status = launch.wait(20)
    assert status == 0, launch.stderr.read()


def test_wider_than_loopback_needs_allow_remote():
    run = subprocess.run([sys.executable, '-m', 'tutorial_controller.ros2.foxglove_bridge', '--ros-args',
                          '-p', 'bind:=0.0.0.0', '-p', 'port:=0'], capture_output=True, text=True, timeout=60)
    assert run.returncode == 2
    assert 'has no authentication: set ~allow_remote true' in run.stdout + run.stderr
