"""The transport tuning's door (``ros1.tuning``): every private rospy/actionlib attribute it relies on exists in
the installed versions (``internals.REQUIRED``), a missing one is found, and a feature meeting one falls back
to its plain path with one error line naming it, as it does with the tuning switched off."""
import io
import socket
import struct

from tutorial_controller.ros1.tuning import Tuning, feature
from tutorial_controller.ros1.tuning import internals


def test_every_relied_on_internal_exists():
    assert internals.missing_attributes() == []


def test_a_missing_internal_is_found():
    absent = [internals.Internal('rospy.topics', '_PublisherImpl', 'no_such_attribute', 'attr', 'x', None),
              internals.Internal('rospy.topics', '_TopicImpl', 'no_such_field', 'source', 'y', None)]
    assert internals.missing_attributes(internals.REQUIRED + absent) == absent


class Bare(object):
    pass


@feature('the bare feature', fallback=lambda tuning, thing: 'plain')
def tuned_path(tuning, thing):
    return thing.impl.connections


def test_a_missing_attribute_degrades_to_the_plain_path_with_one_line():
    lines = []
    tuning = Tuning(True, log_error=lines.append)
    assert tuned_path(tuning, Bare()) == 'plain'
    assert tuned_path(tuning, Bare()) == 'plain'
    assert len(lines) == 1 and 'the bare feature' in lines[0] and "'impl'" in lines[0], lines
    assert not tuning.is_on('the bare feature')


def test_switched_off_it_takes_the_plain_path_and_says_nothing():
    lines = []
    thing = Bare()
    thing.impl = Bare()
    thing.impl.connections = ['tuned']
    assert tuned_path(Tuning(False, log_error=lines.append), thing) == 'plain'
    assert tuned_path(Tuning(True, log_error=lines.append), thing) == ['tuned']
    assert lines == []


def test_nothing_outside_the_door_reaches_a_private_attribute():
    """The names of ``REQUIRED`` that are private (a leading underscore) appear only under ros1/tuning."""
    import os
    import re
    root = os.path.join(os.path.dirname(__file__), '..', '..', 'src', 'tutorial_controller')
    private = sorted({entry.attribute for entry in internals.REQUIRED if entry.attribute.startswith('_')})
    offenders = []
    for folder, _, names in os.walk(root):
        if os.path.join('ros1', 'tuning') in folder:
            continue
        for name in names:
            if name.endswith('.py'):
                path = os.path.join(folder, name)
                text = open(path).read()
                offenders += ['%s: %s' % (os.path.relpath(path, root), attribute) for attribute in private
                              if re.search(r'\.%s\b' % re.escape(attribute), text)]
    assert offenders == []


def test_rospy_reads_again_when_a_batched_read_times_out_empty():
    # readers.receive_batch relies on it: recv_buff takes EAGAIN (SO_RCVTIMEO expired, no byte) as "nothing
    # yet", and keeps what a timed-out read returns. A real TCP connection on loopback, as rospy's.
    from rospy.impl.tcpros_base import recv_buff
    listener = socket.socket()
    listener.bind(('127.0.0.1', 0))
    listener.listen(1)
    writer = socket.create_connection(listener.getsockname())
    reader, _ = listener.accept()
    listener.close()
    try:
        reader.setsockopt(socket.SOL_SOCKET, socket.SO_RCVTIMEO, struct.pack('ll', 0, 20000))
        reader.setsockopt(socket.SOL_SOCKET, socket.SO_RCVLOWAT, 100)
        buffer = io.BytesIO()
        assert recv_buff(reader, buffer, 65536) == 0            # 20 ms, nothing: no error, nothing read
        writer.sendall(b'x' * 28)
        assert recv_buff(reader, buffer, 65536) == 28           # fewer than 100 bytes, handed over after 20 ms
        assert buffer.getvalue() == b'x' * 28
    finally:
        reader.close()
        writer.close()


def test_every_feature_is_named_in_one_table():
    """The features the door's functions declare and those ``REQUIRED`` names are the ones ``FEATURES``
    describes (the names ``TUTORIAL_CONTROLLER_TUNING_OFF`` takes)."""
    import importlib
    import inspect
    from tutorial_controller.ros1.tuning.switch import FEATURES
    declared = set()
    for module in ('publishers', 'clock', 'readers', 'actions'):
        source = inspect.getsource(importlib.import_module('tutorial_controller.ros1.tuning.' + module))
        module_globals = vars(importlib.import_module('tutorial_controller.ros1.tuning.' + module))
        import re
        for constant in re.findall(r'@feature\((\w+)', source):
            declared.add(module_globals[constant])
    assert declared == set(FEATURES)
    assert {entry.feature for entry in internals.REQUIRED} <= set(FEATURES)


def test_the_environment_switches_features_off_one_by_one(monkeypatch):
    from tutorial_controller.ros1.tuning.switch import FEATURES_OFF_ENV
    monkeypatch.setenv(FEATURES_OFF_ENV, 'clock-batching, raw-reads')
    tuning = Tuning(True)
    assert not tuning.is_on('clock-batching') and not tuning.is_on('raw-reads') and tuning.is_on('sync-publishers')


def test_every_internal_was_read_in_noetic():
    """Each entry says whether Noetic's rospy/actionlib have it: a new one must be looked up there first."""
    assert [entry for entry in internals.REQUIRED if entry.noetic is None] == []
