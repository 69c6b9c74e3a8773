"""``tutorial_ros2 topic pub|echo|hz``: ``ros2 topic``'s three commands the chapter's steps need.

``pub`` writes reliably, as the package's command publishers do, from when a subscriber has matched
(``--wait`` s at most), so that discovery loses no message; with ``--once`` it waits for the subscribers'
acknowledgement and exits; otherwise it repeats at ``--rate`` Hz (on the node's clock, ROS time) until Ctrl-C or
``--times``. ``echo`` and ``hz`` read reliably, history ``DEPTH`` (every publisher of the package is
reliable), the type taken from the graph unless named; ``hz``'s rate is of the reception times, over the
last ``--window`` messages, printed once a second: DDS's (when the middleware received each message, on the
system clock, so that the tool's own executor falling behind does not bunch them), or with ``use_sim_time``
the node's ROS time when each is taken.
"""
import statistics
import threading
import time

from rclpy.qos import QoSProfile, ReliabilityPolicy

from tutorial_controller.ros2.shell.fields import FieldError, from_text, interface_class, to_text


DEPTH = 100
DISCOVERY_S = 5.0   # wall s to wait for a topic's type to be seen in the graph


def reliable():
    return QoSProfile(depth=DEPTH, reliability=ReliabilityPolicy.RELIABLE)


def topic_class(node, topic, named):
    """The message class of ``topic``: ``named`` if given, else its type in the graph (waiting for it)."""
    if named:
        return interface_class(named)
    topic = node.resolve_topic_name(topic)
    deadline = time.monotonic() + DISCOVERY_S
    while time.monotonic() < deadline:
        types = dict(node.get_topic_names_and_types()).get(topic)
        if types:
            return interface_class(types[0])
        time.sleep(0.1)
    raise LookupError('no publisher of %s seen within %g s: name its type' % (topic, DISCOVERY_S))


def pub(node, args, stop):
    msg = from_text(interface_class(args.type), args.values)
    publisher = node.create_publisher(type(msg), args.topic, reliable())
    deadline = time.monotonic() + args.wait
    while publisher.get_subscription_count() == 0 and time.monotonic() < deadline and not stop.is_set():
        time.sleep(0.05)
    if publisher.get_subscription_count() == 0:
        print('no subscriber of %s within %g s: publishing anyway' % (publisher.topic_name, args.wait))
    if args.once:
        print('publisher: beginning loop\npublishing #1: %s\n' % to_text(msg).replace('\n', ', '))
        publisher.publish(msg)
        publisher.wait_for_all_acked()   # reliable: every matched subscriber has it
        return 0
    count = [0]
    done = threading.Event()

    def tick():
        if done.is_set():
            return
        count[0] += 1
        publisher.publish(msg)
        print('publishing #%d: %s' % (count[0], to_text(msg).replace('\n', ', ')), flush=True)
        if args.times and count[0] >= args.times:
            done.set()
    print('publisher: beginning loop', flush=True)
    node.create_timer(1.0 / args.rate, tick)
    while not done.wait(0.1) and not stop.is_set():
        pass
    return 0


def echo(node, args, stop):
    cls = topic_class(node, args.topic, args.type)
    heard = threading.Event()
    count = [0]

    def callback(msg):
        if args.count and count[0] >= args.count:
            return
        count[0] += 1
        print('%s\n---' % to_text(msg), flush=True)
        if args.count and count[0] >= args.count:
            heard.set()
    node.create_subscription(cls, args.topic, callback, reliable())
    while not heard.wait(0.1) and not stop.is_set():
        pass
    return 0


def hz(node, args, stop):
    cls = topic_class(node, args.topic, args.type)
    clock = node.get_clock()
    sim_time = bool(node.get_parameter('use_sim_time').value)
    lock = threading.Lock()
    stamps = []

    def callback(_, info):
        arrived = clock.now().nanoseconds if sim_time else info['received_timestamp']
        with lock:
            stamps.append(arrived)
            del stamps[:-(args.window + 1)]
    node.create_subscription(cls, args.topic, callback, reliable())
    end = time.monotonic() + args.duration if args.duration else None
    while not stop.wait(1.0):
        with lock:
            gaps = [(b - a) * 1e-9 for a, b in zip(stamps, stamps[1:])]
        if not gaps:
            print('no new messages', flush=True)
        else:
            mean = statistics.fmean(gaps)
            print('average rate: %.3f\n\tmin: %.3fs max: %.3fs std dev: %.5fs window: %d'
                  % (1.0 / mean if mean > 0 else float('inf'), min(gaps), max(gaps), statistics.pstdev(gaps),
                     len(gaps) + 1), flush=True)
        if end is not None and time.monotonic() >= end:
            break
    return 0


def add_commands(commands):
    topic = commands.add_parser('topic', help='publish, echo or measure a topic (ros2 topic)').add_subparsers(
        dest='verb', required=True)
    p = topic.add_parser('pub', help='publish a message, once or at a rate')
    p.add_argument('topic')
    p.add_argument('type', help='e.g. std_msgs/msg/Float64')
    p.add_argument('values', nargs='?', default='{}', help='the fields as YAML, e.g. "{data: 1.0}"')
    p.add_argument('-1', '--once', action='store_true', help='publish one message, then exit')
    p.add_argument('-r', '--rate', type=_positive, default=1.0, help='Hz (default 1)')
    p.add_argument('-t', '--times', type=int, default=0, help='exit after this many (default: until Ctrl-C)')
    p.add_argument('-w', '--wait', type=float, default=5.0, help='s to wait for a subscriber before the first')
    p.set_defaults(run=pub)
    e = topic.add_parser('echo', help='print each message')
    e.add_argument('topic')
    e.add_argument('type', nargs='?', help='its type (default: from the graph)')
    e.add_argument('--once', dest='count', action='store_const', const=1, default=0, help='print one, then exit')
    e.add_argument('-n', '--count', type=int, dest='count', help='print this many, then exit')
    e.set_defaults(run=echo)
    h = topic.add_parser('hz', help='print the rate of a topic, once a second')
    h.add_argument('topic')
    h.add_argument('type', nargs='?', help='its type (default: from the graph)')
    h.add_argument('--window', type=int, default=10000, help='messages the rate is taken over')
    h.add_argument('--duration', type=_positive, help='s, then exit (default: until Ctrl-C)')
    h.set_defaults(run=hz)


def _positive(text):
    value = float(text)
    if not value > 0:
        raise ValueError(text)
    return value


__all__ = ['add_commands', 'FieldError']
