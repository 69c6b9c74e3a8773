"""What all the rostests share: waiting on a condition with the test's own (wall-clock) patience, the names
of the goal states, and the goal side of a probe that drives a server through a real action client."""
import threading
import time

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus

STATE_NAMES = {value: name for name, value in vars(GoalStatus).items() if name.isupper()}
TERMINAL = (GoalStatus.PREEMPTED, GoalStatus.SUCCEEDED, GoalStatus.ABORTED, GoalStatus.REJECTED,
            GoalStatus.RECALLED, GoalStatus.LOST)


def wait_until(predicate, timeout, poll=0.005):
    """True once predicate() holds, False after timeout wall seconds."""
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline or rospy.is_shutdown():
            return bool(predicate())
        time.sleep(poll)
    return True


def node_pid(name):
    """The process id of the node ``name`` (its slave API's getPid)."""
    import xmlrpc.client
    import rosgraph
    master = rosgraph.Master(rospy.get_name())
    code, _, pid = xmlrpc.client.ServerProxy(master.lookupNode(name)).getPid(rospy.get_name())
    if code != 1:
        raise RuntimeError('getPid of %s failed' % name)
    return pid


def listening(topic, publisher_topic):
    """True once the node that publishes ``publisher_topic`` has a live subscription to ``topic`` (asked as
    ``rosnode info`` does, through the master and the node's getBusInfo)."""
    import xmlrpc.client
    import rosgraph
    master = rosgraph.Master(rospy.get_name())
    publishers = dict(master.getSystemState()[0]).get(publisher_topic, [])
    for node in publishers:
        code, _, connections = xmlrpc.client.ServerProxy(master.lookupNode(node)).getBusInfo(rospy.get_name())
        if code == 1 and any(c[2] == 'i' and c[4] == topic and c[5] for c in connections):
            return True
    return False


def sends_to_me(node, topic):
    """True once ``node`` holds a live outbound connection on ``topic`` to this node (its getBusInfo)."""
    return sends_to(node, topic, rospy.get_name())


def sends_to(node, topic, destination):
    """True once ``node`` holds a live outbound connection on ``topic`` to the node ``destination``."""
    import xmlrpc.client
    import rosgraph
    me = rospy.get_name()
    try:
        uri = rosgraph.Master(me).lookupNode(node)
        code, _, connections = xmlrpc.client.ServerProxy(uri).getBusInfo(me)
    except Exception:
        return False
    return code == 1 and any(c[1] == destination and c[2] == 'o' and c[4] == topic and c[5] for c in connections)


def publishers_send_to_me(topic):
    """True once every node the master lists as publishing ``topic`` sends it to this node (``sends_to_me``).
    A subscriber counts a connection once the publisher's header came, but rospy's publisher writes that
    header before it adds the connection to those it publishes to (``topic_connection_handler``), so a
    message published in between is not sent (a goal's abort command right after the probe counted its
    connection, say)."""
    import rosgraph
    publishers = dict(rosgraph.Master(rospy.get_name()).getSystemState()[0]).get(topic, [])
    return bool(publishers) and all(sends_to_me(node, topic) for node in publishers)


class LogWatch(object):
    """What the nodes say on /rosout (rostest starts no rosout node, so straight from each node): a
    node's own evidence that it saw something, where a test would otherwise sleep and hope.
    ``wait_connected(node)`` before causing the event: a line sent before the connection is lost."""

    def __init__(self):
        from rosgraph_msgs.msg import Log
        self.lock = threading.Lock()
        self.lines = []   # (node name, level, text, ROS time s of the node's stamp)
        self._sub = rospy.Subscriber('/rosout', Log, self._on_log, queue_size=None)

    def _on_log(self, msg):
        with self.lock:
            self.lines.append((msg.name, msg.level, msg.msg, msg.header.stamp.to_sec()))

    def wait_connected(self, node, timeout=30.0):
        return wait_until(lambda: sends_to_me(node, '/rosout'), timeout, poll=0.05)

    def said(self, node, text):
        """The lines of ``node`` (e.g. '/TutorialServer') that contain ``text``."""
        with self.lock:
            return [line for line in self.lines if line[0] == node and text in line[2]]

    def wait_said(self, node, text, timeout=10.0):
        return wait_until(lambda: self.said(node, text), timeout)


class ActionProbe(object):
    """Sends goals through ``actionlib.ActionClient(action_name, action_class)``, keeps their handles and
    waits on their states; ``lock`` guards what a subclass records from its callbacks."""

    def __init__(self, action_name, action_class):
        self.lock = threading.Lock()
        self.client = actionlib.ActionClient(action_name, action_class)
        self._handles = []

    def _send_goal(self, goal, **callbacks):
        handle = self.client.send_goal(goal, **callbacks)
        self._handles.append(handle)
        return handle

    @staticmethod
    def status(handle):
        try:
            return handle.get_goal_status()
        except Exception:
            return None

    def wait_active(self, handle, timeout=10.0):
        """True once the goal is ACTIVE; False at once if it ended first (its end printed: the server
        logs at most one goal end of a kind a second), or after ``timeout`` wall s."""
        wait_until(lambda: self.status(handle) == GoalStatus.ACTIVE
                   or handle.get_comm_state() == actionlib.CommState.DONE, timeout)
        status = self.status(handle)
        if status != GoalStatus.ACTIVE:
            print('goal not active: %s: %s' % (STATE_NAMES.get(status), handle.get_goal_status_text()))
        return status == GoalStatus.ACTIVE

    def wait_terminal(self, handle, timeout=10.0):
        """(status, status text, result.ok or None) once the goal is done or after ``timeout`` wall s."""
        wait_until(lambda: handle.get_comm_state() == actionlib.CommState.DONE, timeout)
        result = handle.get_result()
        return self.status(handle), handle.get_goal_status_text(), None if result is None else result.ok

    def cancel_all(self):
        for handle in self._handles:
            if handle.get_comm_state() != actionlib.CommState.DONE:
                handle.cancel()


class StalledSubscriber(object):
    """A subscriber that connects to ``topic``'s publisher ``node`` over TCPROS and then never reads (a
    suspended ``rostopic echo``), with a small receive buffer so that the publisher's socket fills in
    seconds, not minutes. ``connected()`` asks the publisher (getBusInfo, as ``rosnode info`` does)
    whether it still holds the connection."""

    def __init__(self, node, topic, msg_class, receive_buffer=4096):
        import socket
        import struct
        import xmlrpc.client
        import rosgraph
        self.topic = topic
        self.caller_id = '%s_stalled_%s' % (rospy.get_name(), topic.strip('/').replace('/', '_'))
        uri = rosgraph.Master(self.caller_id).lookupNode(node)
        self.node = xmlrpc.client.ServerProxy(uri)
        code, message, protocol = self.node.requestTopic(self.caller_id, topic, [['TCPROS']])
        if code != 1:
            raise RuntimeError('requestTopic %s from %s: %s' % (topic, node, message))
        _, host, port = protocol
        self.socket = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.socket.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, receive_buffer)   # before connect
        self.socket.connect((host, port))
        fields = [('callerid', self.caller_id), ('topic', topic), ('md5sum', msg_class._md5sum),
                  ('type', msg_class._type), ('tcp_nodelay', '1')]
        encoded = [('%s=%s' % field).encode() for field in fields]
        body = b''.join(struct.pack('<I', len(field)) + field for field in encoded)
        self.socket.sendall(struct.pack('<I', len(body)) + body)
        self.socket.settimeout(10.0)
        length = struct.unpack('<I', self._read(4))[0]
        self.header = self._read(length)   # the publisher's reply; from here on nothing is read

    def _read(self, size):
        data = b''
        while len(data) < size:
            chunk = self.socket.recv(size - len(data))
            if not chunk:
                raise RuntimeError('connection closed during the handshake')
            data += chunk
        return data

    def connected(self):
        """Whether the publisher still lists this connection among its own."""
        code, _, connections = self.node.getBusInfo(self.caller_id)
        if code != 1:
            raise RuntimeError('getBusInfo failed')
        return any(c[1] == self.caller_id and c[4] == self.topic for c in connections)

    def close(self):
        self.socket.close()


def receive_every_message(subscriber):
    """No message dropped on the connections ``subscriber`` has now (a test's probe of /clock). rospy fixes a
    connection's queue when it connects, from the topic's queue size then; on sim time rospy's own /clock
    subscriber (queue 1) comes first, so a later subscriber's ``queue_size`` does not reach the connection it
    shares. Reaches into rospy (``TCPROSTransport.protocol.queue_size``): tests only. Call it once a message
    has arrived (the connection is listed by then)."""
    for conn in list(subscriber.impl.connections):
        conn.protocol.queue_size = None
