"""Every private rospy/actionlib attribute the package relies on exists in the installed versions
(``ros.rospy_internals.REQUIRED``), so an upgrade that drops one fails here, in seconds, instead of switching
a feature (the stall guard, the clock take-over, time-jump handling) off at run time."""
from tutorial_controller.ros import rospy_internals


def test_every_relied_on_internal_exists():
    assert rospy_internals.missing_attributes() == []


def test_a_missing_internal_is_found():
    original = list(rospy_internals.REQUIRED)
    try:
        rospy_internals.REQUIRED.append(('rospy.topics', '_PublisherImpl', 'no_such_attribute', 'attr', 'x'))
        rospy_internals.REQUIRED.append(('rospy.topics', '_TopicImpl', 'no_such_field', 'source', 'y'))
        assert rospy_internals.missing_attributes() == [
            ('rospy.topics', '_PublisherImpl', 'no_such_attribute', 'x'),
            ('rospy.topics', '_TopicImpl', 'no_such_field', 'y')]
    finally:
        rospy_internals.REQUIRED[:] = original


def test_missing_internals_name_the_feature():
    class Bare(object):
        pass
    try:
        rospy_internals.connection_sockets(Bare(), 'the stall guard')
    except rospy_internals.InternalsMissing as error:
        assert 'the stall guard is off' in str(error) and error.feature == 'the stall guard'
    else:
        raise AssertionError('no InternalsMissing')


def test_rospy_reads_again_when_a_batched_read_times_out_empty():
    # set_receive_batch relies on it: recv_buff takes EAGAIN (SO_RCVTIMEO expired, no byte) as "nothing
    # yet", and keeps what a timed-out read returns. A real TCP connection on loopback, as rospy's.
    import io
    import socket
    import struct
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
