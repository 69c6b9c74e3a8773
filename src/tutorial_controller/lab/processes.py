"""Starting and stopping ROS processes from a driver (the demo, the experiment, the benches).

A driver's own patience is wall-clock (``wait_until``); everything it records is ROS time.

- ``RosSession(node_name, use_sim_time)``: a private master on a free port, this process a node of it.
- ``start_launch(launch_file, **args)``: ``roslaunch tutorial_controller <file> arg:=value...``, headless
  on sim time by default, on the RosSession's master.
- ``launch_on_own_master(launch_file, **args)``: the same with roslaunch starting a master of its own on a
  free port; returns (process, env for the processes that talk to it).
- ``stop_process(process)``: SIGINT to its process group (roslaunch stops its nodes), SIGKILL after a
  timeout. ``Running(*processes)``: a context manager that does that on exit.
- ``Terminal()``: a pseudo-terminal such as roslaunch runs in, read by a thread of its own as a terminal
  emulator reads it; ``start_process(command, terminal=...)`` / ``start_launch(..., terminal=...)`` put a
  process's output on it (with ``output:=screen`` its nodes write there too). ``stop()`` / ``resume()``
  are the terminal's Ctrl-S / Ctrl-Q: while it is stopped, a write to it waits.
"""
import os
import pty
import signal
import socket
import subprocess
import termios
import threading
import time

from tutorial_controller.lab.step_compare import wait_until  # noqa: F401 (the drivers' patience)

HEADLESS_SIM_TIME = {'use_sim_time': 'true', 'gui': 'false', 'output': 'log'}




def free_port():
    with socket.socket() as sock:
        sock.bind(('localhost', 0))
        return sock.getsockname()[1]


def start_process(command, env=None, terminal=None):
    """In its own process group (see stop_process), its output discarded (or on ``terminal``)."""
    if terminal is None:
        return subprocess.Popen(command, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                start_new_session=True)
    return subprocess.Popen(command, env=env, stdin=terminal.fd, stdout=terminal.fd, stderr=terminal.fd,
                            start_new_session=True)


class Terminal(object):
    """See the module docstring. ``text()``: all that was written to it and read so far."""
    STOP, START = b'\x13', b'\x11'   # XOFF and XON, what Ctrl-S and Ctrl-Q send

    def __init__(self):
        self._master, self.fd = pty.openpty()
        attributes = termios.tcgetattr(self.fd)
        attributes[0] |= termios.IXON            # output flow control, as a terminal's line discipline has
        termios.tcsetattr(self.fd, termios.TCSANOW, attributes)
        self._lock = threading.Lock()
        self._chunks = []
        self._reader = threading.Thread(target=self._read, name='terminal', daemon=True)
        self._reader.start()

    def _read(self):
        while True:
            try:
                chunk = os.read(self._master, 65536)
            except OSError:          # closed
                return
            if not chunk:
                return
            with self._lock:
                self._chunks.append(chunk)

    def text(self):
        with self._lock:
            return b''.join(self._chunks).decode('utf-8', 'replace')

    def stop(self):
        os.write(self._master, self.STOP)

    def resume(self):
        os.write(self._master, self.START)

    def close(self):
        self.resume()
        os.close(self.fd)
        os.close(self._master)


def stop_process(process, timeout=20.0):
    if process.poll() is None:
        os.killpg(process.pid, signal.SIGINT)
        try:
            process.wait(timeout)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()


def _launch_command(launch_file, args, defaults=True):
    args = dict(HEADLESS_SIM_TIME if defaults else {}, **args)
    return ['tutorial_controller', launch_file] + ['%s:=%s' % kv for kv in sorted(args.items())]


def start_launch(launch_file, terminal=None, **args):
    return start_process(['roslaunch'] + _launch_command(launch_file, args), terminal=terminal)


def launch_on_own_master(launch_file, **args):
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port)
    return start_process(['roslaunch', '-p', str(port)] + _launch_command(launch_file, args), env), env


class Running(object):
    """Processes started for one run, stopped (SIGINT to their group) on exit."""

    def __init__(self, *processes):
        self.processes = processes

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        for process in reversed(self.processes):
            stop_process(process)


class RosSession(object):
    """A private ROS master for the driver process, with /use_sim_time set before this node starts."""

    def __init__(self, node_name, use_sim_time=True):
        port = free_port()
        os.environ['ROS_MASTER_URI'] = 'http://localhost:%d' % port
        self.core = start_process(['roscore', '-p', str(port)])
        import rosgraph
        master = rosgraph.Master('/' + node_name)
        if not wait_until(lambda: rosgraph.is_master_online(), 30.0, 0.1):
            self.stop()
            raise RuntimeError('the ROS master did not start')
        master.setParam('/use_sim_time', use_sim_time)
        import rospy
        rospy.init_node(node_name, disable_signals=True)

    def stop(self):
        stop_process(self.core)
