"""The exit watchdog (``process.exit_watchdog``) in a process of its own whose main thread is stuck: after a
stop signal it exits with status 1 when the node's own stop is late; once the teardown stage is armed, it
gives the teardown its own time and exits with the node's status, the line naming the stage."""
import os
import subprocess
import sys
import time

SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'src')
STUCK = 'import time; time.sleep(30)'


def run(arming):
    """(exit status, wall s from the child's start to its exit, stderr) of a child that arms the watchdog
    (``arming``: Python lines with ``exit_watchdog`` imported) and then hangs."""
    code = 'from tutorial_controller.process import exit_watchdog\n%s\n%s' % (arming, STUCK)
    start = time.monotonic()
    done = subprocess.run([sys.executable, '-c', code], env=dict(os.environ, PYTHONPATH=SRC), capture_output=True,
                          text=True, timeout=20)
    return done.returncode, time.monotonic() - start, done.stderr


def test_a_stop_not_done_in_time_exits_with_status_1():
    status, took, stderr = run('exit_watchdog.start(0.3, 2)')
    assert status == 1, stderr
    assert 'not stopped 0.3 s after signal 2; exiting now' in stderr and 'Main thread at' in stderr
    assert took < 10


def test_a_teardown_cut_short_exits_with_the_nodes_status_after_its_own_time():
    status, took, stderr = run('exit_watchdog.start(0.3, 2)\nexit_watchdog.bound_teardown(1.5, 2)')
    assert status == 2, stderr
    assert 'middleware teardown not done in 1.5 s' in stderr and 'not stopped' not in stderr
    assert took >= 1.5   # the stop stage's 0.3 s no longer counts


def test_a_clean_exit_never_waits_for_it():
    status, took, stderr = run('exit_watchdog.start(5.0, 2)\nimport os; os._exit(0)')
    assert status == 0 and took < 5.0 and stderr == ''
