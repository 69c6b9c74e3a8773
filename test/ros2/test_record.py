"""Recording on ROS 2 (``ros2.launch ... record:=true``, node ``ros2.recorder``): the launcher's bag is a
rosbag2 folder with MCAP storage holding the topics of the launch file's ``rosbag record`` by their ROS 2
names, read back here with rosbags (rosbag2's format, the package's action types from ``record.definitions``)
and with mcap's ROS 2 decoder (the MCAP file by its own schemas, as Foxglove reads it). No message is lost:
each topic's count in the bag is its publishers' sequence numbers' span, and the test's own subscription
(its own reader of the same writers) saw the same messages in the same order. An existing bag folder is
refused before anything starts."""
import glob
import math
import os
import signal
import subprocess
import sys

import numpy
import yaml
from geometry_msgs.msg import Vector3
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.rosbag2 import Reader
from std_msgs.msg import Float64

from tutorial_controller.record.bag_writer import RECEIVED_KEY
from tutorial_controller.record.definitions import typestore
from tutorial_controller.record.topics import ros2_topics

LAUNCH = [sys.executable, '-m', 'tutorial_controller.ros2.launch']


def test_the_bag_holds_every_message_of_the_run(probe, tmp_path):
    bag = str(tmp_path / 'run.bag')    # a ROS 1 style name: the folder is run
    errors = probe.listen(Vector3, '/control/error')
    launch = subprocess.Popen(LAUNCH + ['tutorial', 'record:=true', 'bag:=' + bag, 'real_time_factor:=2',
                                        'output:=log'], stderr=subprocess.PIPE, text=True)
    try:
        node = probe.node
        command = probe.publisher(Float64, '/cmd_pos')   # the recorder subscribes a topic once it has a writer
        # every recorded topic read by the recorder and one more (the probe, a node or the client)
        probe.wait_for(lambda: all(node.count_subscribers(topic) >= 2 for topic in ros2_topics('tutorial.launch')),
                       60, 'the nodes and the recorder')
        command.publish(Float64(data=1.0))
        probe.wait_for(lambda: any(m.x == 1.0 and abs(m.y - 1.0) < 0.2 for _, _, m in probe.messages('/control/error')),
                       90, 'the servo near 1.0')
        command.publish(Float64(data=-0.5))
        probe.wait_for(lambda: any(m.x == -0.5 for _, _, m in probe.messages('/control/error')), 30, 'the second goal')
        probe.wait_for(lambda: any(m.x == -0.5 and abs(m.y + 0.5) < 0.05 for _, _, m in probe.messages('/control/error')),
                       90, 'the servo near -0.5')
        probe.wait_for(lambda: sum(m.x == -0.5 for _, _, m in probe.messages('/control/error')) > 300, 90,
                       '3 s of the second goal')
    finally:
        launch.send_signal(signal.SIGINT)
        status = launch.wait(20)
    assert status == 0, launch.stderr.read()
    folder = str(tmp_path / 'run')
    assert sorted(os.listdir(folder)) == ['metadata.yaml', 'run.mcap']

    store = typestore()
    by_topic = {}
    with open(os.path.join(folder, 'metadata.yaml')) as stream:   # rosbag2's own metadata file
        info = yaml.safe_load(stream)['rosbag2_bagfile_information']
    assert (info['version'], info['storage_identifier']) == (9, 'mcap')
    counts = yaml.safe_load(info['custom_data'][RECEIVED_KEY])
    with Reader(folder) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        for connection, stamp, raw in reader.messages():
            by_topic.setdefault(connection.topic, []).append((stamp, store.deserialize_cdr(raw, connection.msgtype)))
    assert sorted(by_topic) == sorted(ros2_topics('tutorial.launch')), sorted(by_topic)
    assert types['/pid_control/_action/feedback'] == 'tutorial_controller_interfaces/action/Tutorial_FeedbackMessage'
    for topic, messages in sorted(by_topic.items()):
        count = counts[topic]
        spans = sum(p['last'] - p['first'] + 1 for p in count['publishers'])
        print('%s: %d in the bag, publishers %s, dropped %d' % (topic, len(messages), count['publishers'],
                                                               count['dropped']))
        assert len(messages) == count['written'] == count['received'] == spans, (topic, count)
        assert count['dropped'] == 0
        # every other writer may have begun before DDS matched the recorder's reader (under load, the server's
        # first feedback): the bag holds all from its first on, as the spans above say
        if topic == '/cmd_pos':   # the probe's, written once the recorder reads it: from the first
            assert [p['first'] for p in count['publishers']] == [1], (topic, count)
        stamps = [stamp for stamp, _ in messages]
        assert stamps == sorted(stamps), '%s: stamps go back' % topic

    # the bag's /control/error against the test's own reader of the same writer: the same messages, in order
    bag_errors = [(m.x, m.y, m.z) for _, m in by_topic['/control/error']]
    first, last = counts['/control/error']['publishers'][0]['first'], counts['/control/error']['publishers'][0]['last']
    heard = {n: (m.x, m.y, m.z) for n, _, m in probe.numbered('/control/error')}
    both = [n for n in range(first, last + 1) if n in heard]
    assert len(both) > 0.9 * len(bag_errors), (len(both), len(bag_errors))
    assert all(heard[n] == bag_errors[n - first] for n in both)
    assert [v for _, m in by_topic['/cmd_pos'] for v in [m.data]] == [1.0, -0.5]
    # the package's own action type decoded: the feedback follows the servo, the status knows both goals
    positions = [m.feedback.position for _, m in by_topic['/pid_control/_action/feedback']]
    assert positions and all(math.isfinite(p) for p in positions) and abs(positions[-1] + 0.5) < 0.5
    goals = {bytes(s.goal_info.goal_id.uuid) for _, m in by_topic['/pid_control/_action/status'] for s in m.status_list}
    assert len(goals) == 2
    # the MCAP file read by its own schemas (mcap's ROS 2 decoder, as Foxglove decodes ros2msg/cdr), the
    # standard types; the action feedback's schema decoded above from the same text (mcap_ros2's vendored
    # rosidl parser refuses the underscore of ROS 2's generated action type names)
    mcap_counts = {}
    with open(glob.glob(os.path.join(folder, '*.mcap'))[0], 'rb') as stream:
        mcap = make_reader(stream, decoder_factories=[DecoderFactory()])
        summary = mcap.get_summary()
        for channel in summary.channels.values():
            schema = summary.schemas[channel.schema_id]
            assert (schema.encoding, channel.message_encoding) == ('ros2msg', 'cdr')
            assert schema.name == types[channel.topic] and schema.data
        standard = [c.topic for c in summary.channels.values() if '/msg/' in types[c.topic]]
        for _, channel, _, decoded in mcap.iter_decoded_messages(topics=standard):
            mcap_counts[channel.topic] = mcap_counts.get(channel.topic, 0) + 1
            if channel.topic == '/control/error':
                assert numpy.isfinite([decoded.x, decoded.y, decoded.z]).all()
    assert mcap_counts == {t: len(by_topic[t]) for t in standard}


def test_an_existing_bag_folder_is_refused(tmp_path):
    run = subprocess.run(LAUNCH + ['fuzzycontrol', 'record:=true', 'bag:=' + str(tmp_path)],
                         capture_output=True, text=True, timeout=30)
    assert run.returncode == 2
    assert run.stderr.strip() == 'launch: bag %s exists: remove it or give another bag:=' % tmp_path
