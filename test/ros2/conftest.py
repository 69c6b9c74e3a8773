"""The ROS 2 tests' harness: real rclpy on Fast DDS, loopback only, a ROS domain of this run's own.

Run with the ROS 2 venv's python (``tools/ros2_env.sh python -m pytest test/ros2``; tools/run_tests.sh does).
The domain is taken with a lock file (``/tmp/tutorial_controller-ros2-domain-<id>.lock``, the first free
id of 1-100 from a random start), so that runs side by side on one machine never hear each other. The
nodes under test run as processes of their own (``Node``); the test's own node (``probe``) records what
they publish on an executor thread, each message with the wall times DDS gives it: when its writer sent it
(the node's own clock) and when it was received; neither depends on how far the probe's thread lags.
"""
import fcntl
import os
import random
import signal
import subprocess
import sys
import threading
import time

import pytest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..')


def take_domain():
    start = random.randrange(100)
    for k in range(100):
        domain = 1 + (start + k) % 100
        handle = open('/tmp/tutorial_controller-ros2-domain-%d.lock' % domain, 'w')
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        return domain, handle
    raise RuntimeError('no free ROS domain in 1-100')


def pytest_configure(config):
    # lark (rosidl's parser, loaded by rclpy) imports modules Python 3.11 deprecates
    config.addinivalue_line('filterwarnings', 'ignore::DeprecationWarning:lark.utils')
    domain, config._ros_domain_lock = take_domain()
    logs = os.path.join(os.environ.get('TEST_OUTPUT', os.path.join(ROOT, 'output', 'test')), 'ros2')
    os.makedirs(logs, exist_ok=True)
    os.environ.update(ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
                      ROS_HOME=logs, ROS_LOG_DIR=os.path.join(logs, 'log'))
    config._ros_logs = logs
    print('ROS 2 tests on domain %d, logs in %s' % (domain, logs))


@pytest.fixture(scope='package')
def logs(pytestconfig):
    return pytestconfig._ros_logs


class Node(object):
    """A node of the package as a process: ``python -m module --ros-args ...``, output to a file."""

    def __init__(self, logs, module, params=(), namespace=None, args=(), ros_args=()):
        self.module = module
        self.log_path = os.path.join(logs, '%s-%d.log' % (module.rsplit('.', 1)[-1], time.monotonic_ns()))
        args = [sys.executable, '-m', module] + list(args) + ['--ros-args']
        if namespace:
            args += ['-r', '__ns:=' + namespace]
        args += list(ros_args)     # e.g. --params-file FILE
        for name, value in params:
            args += ['-p', '%s:=%s' % (name, value)]
        self._log = open(self.log_path, 'w')
        self.process = subprocess.Popen(args, stdout=self._log, stderr=subprocess.STDOUT, cwd=ROOT)

    def output(self):
        with open(self.log_path) as f:
            return f.read()

    def wait(self, timeout):
        try:
            return self.process.wait(timeout)
        except subprocess.TimeoutExpired:
            return None

    def kill(self):
        """SIGKILL: the node dies at once, as a crashed one does."""
        self.process.kill()
        self.process.wait()

    def stop(self, signum=signal.SIGINT):
        """Signals the node; returns (exit status, wall s it took), killing it past 10 s."""
        if self.process.poll() is not None:
            return self.process.returncode, 0.0
        start = time.monotonic()
        self.process.send_signal(signum)
        status = self.wait(10.0)
        took = time.monotonic() - start
        if status is None:
            self.process.kill()
            self.process.wait()
        self._log.close()
        return status, took


@pytest.fixture
def nodes(logs):
    """Starts nodes (``nodes(module, params, namespace)``); each must stop cleanly on SIGINT afterwards."""
    started = []

    def start(module, params=(), namespace=None, args=(), ros_args=()):
        node = Node(logs, module, params, namespace, args, ros_args)
        started.append(node)
        return node
    yield start
    for node in started:     # the stop itself is test_servo_sim's and test_air2's to judge
        node.stop()


class Probe(object):
    """The test's node: subscriptions that record (sent ns, received ns, message), the wall times (system
    clock) of DDS's sample info; publishers to drive nodes."""

    def __init__(self, node):
        self.node = node
        self.lock = threading.Lock()
        self.heard = {}
        self._numbers = {}   # topic -> the publication sequence number of each message heard, in order

    def listen(self, msg_class, topic, qos=None):
        """Records every message of ``topic``: reliable, and a history of 1000 (the probe's executor, a
        Python thread on a busy machine, may fall behind a 1 kHz topic for a while)."""
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        record = self.heard.setdefault(topic, [])
        numbers = self._numbers.setdefault(topic, [])

        def callback(msg, info):
            with self.lock:
                record.append((info['source_timestamp'], info['received_timestamp'], msg))
                numbers.append(info.get('publication_sequence_number'))
        self.node.create_subscription(msg_class, topic, callback,
                                      qos or QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE))
        return record

    def written(self, topic):
        """How many messages the topic's one writer has sent, as the sequence number of the newest heard
        says: a history-1 writer (the commands') replaces a sample not yet delivered, so the count heard
        may be short of what was sent."""
        with self.lock:
            return max((n for n in self._numbers.get(topic, ()) if n is not None), default=0)

    def numbered(self, topic):
        """(publication sequence number, sent ns, message) of every message heard: what the writer sent
        between two heard ones, even where the probe's executor fell behind and the writer's history
        replaced samples."""
        with self.lock:
            return [(n, sent, m) for n, (sent, _, m) in zip(self._numbers.get(topic, ()), self.heard.get(topic, ()))]

    def messages(self, topic):
        with self.lock:
            return list(self.heard.get(topic, ()))

    def wait_for(self, condition, timeout, what):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if condition():
                return
            time.sleep(0.01)
        raise AssertionError('timed out after %g s waiting for %s' % (timeout, what))

    def cancel(self, timer):
        """Cancels ``timer`` from the probe's executor thread: canceled from another thread between the
        executor's wait and its call, rclpy raises "timer is canceled" in the executor's thread, which ends."""
        canceled = threading.Event()

        def cancel():
            timer.cancel()
            canceled.set()
        self.node.executor.create_task(cancel)
        assert canceled.wait(10), 'the probe executor did not cancel its timer'

    def publisher(self, msg_class, topic):
        from tutorial_controller.ros2 import qos as profiles
        return self.node.create_publisher(msg_class, topic, profiles.commands())


@pytest.fixture(scope='package')
def rclpy_context():
    import rclpy
    rclpy.init(args=[])
    yield rclpy
    rclpy.try_shutdown()


@pytest.fixture
def probe(rclpy_context):
    from tutorial_controller.ros2.node import Spinner
    node = rclpy_context.create_node('probe_%d' % os.getpid())
    spinner = Spinner(node)
    yield Probe(node)
    spinner.stop(timeout=2.0)
    node.destroy_node()


def ns(stamp):
    return stamp.sec * 1000000000 + stamp.nanosec


def ros1_command(*command):
    """A command in the ROS 1 environment (``tools/env.sh``), with the ROS 2 environment's variables taken
    out: the two never share an interpreter."""
    env = {k: v for k, v in os.environ.items()
           if k not in ('PYTHONPATH', 'AMENT_PREFIX_PATH', 'LD_LIBRARY_PATH', 'VIRTUAL_ENV', 'ROS_DOMAIN_ID')}
    venv2 = os.path.dirname(sys.executable)
    env['PATH'] = os.pathsep.join(p for p in env.get('PATH', '').split(os.pathsep) if p != venv2)
    return [os.path.join(ROOT, 'tools', 'env.sh')] + list(command), env
