"""The ROS 2 launcher (``ros2.launch``): a scenario's node set comes up with its arguments, Ctrl-C (SIGINT)
stops every node and the launcher exits 0; an argument that is ROS 1's only is refused with a line."""
import signal
import subprocess
import sys
import time


def test_fuzzycontrol_comes_up_and_sigint_stops_every_node(probe, logs):
    launch = subprocess.Popen([sys.executable, '-m', 'tutorial_controller.ros2.launch', 'fuzzycontrol',
                               'real_time_factor:=2', 'output:=log'], stderr=subprocess.PIPE, text=True)
    node = probe.node
    probe.wait_for(lambda: node.count_subscribers('/cmd_pos') and node.count_publishers('/control/error')
                   and node.count_publishers('/clock'), 60, 'servo_sim, FuzzyServer and FuzzyClient')
    children = [int(pid) for pid in open('/proc/%d/task/%d/children' % (launch.pid, launch.pid)).read().split()]
    assert len(children) == 3
    start = time.monotonic()
    launch.send_signal(signal.SIGINT)
    assert launch.wait(15) == 0, launch.stderr.read()
    print('stopped in %.2f s' % (time.monotonic() - start))
    alive = [pid for pid in children if _alive(pid)]
    assert not alive, alive


def _alive(pid):
    try:
        with open('/proc/%d/stat' % pid) as stat:
            return stat.read().split(')')[-1].split()[0] != 'Z'
    except OSError:
        return False


def test_a_ros1_only_argument_is_refused():
    run = subprocess.run([sys.executable, '-m', 'tutorial_controller.ros2.launch', 'tutorial', 'rviz:=true'],
                         capture_output=True, text=True, timeout=30)
    assert run.returncode == 2 and run.stderr.strip() == 'launch: argument rviz is not on ROS 2: RViz has no wheel on PyPI'
