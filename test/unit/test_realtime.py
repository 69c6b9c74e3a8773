"""realtime.use_round_robin on a real child process (no master): every thread on SCHED_RR where the
process has the right to it, else refused with nothing left switched."""
import json
import os
import subprocess
import sys

import pytest

from tutorial_controller.control import realtime
from tutorial_controller.control.realtime import use_round_robin

# The child carries the module's own source: run as nobody (below) it may not read the checkout or the venv.
REALTIME_SOURCE = open(realtime.__file__).read()
CHILD = REALTIME_SOURCE + r'''
import json, os, threading
stop = threading.Event()
workers = [threading.Thread(target=stop.wait) for _ in range(3)]
for w in workers:
    w.start()
try:
    outcome = {'switched': use_round_robin(7)}
except OSError as error:
    outcome = {'refused': error.errno}
try:
    later = []
    t = threading.Thread(target=lambda: later.append(policy_of()))
    t.start(); t.join()
    outcome['threads'] = []
    for tid in os.listdir('/proc/self/task'):
        try:
            outcome['threads'].append(policy_of(int(tid)))
        except ProcessLookupError:   # a thread that ended after the listing (the joined one, say)
            pass
    outcome['started_later'] = later[0]
finally:   # else the workers wait for ever and the child with them
    stop.set()
print(json.dumps(outcome))
'''


def may_use_realtime():
    """CAP_SYS_NICE in the effective set, or an rtprio limit of at least 7."""
    with open('/proc/self/status') as f:
        caps = int(next(line for line in f if line.startswith('CapEff:')).split()[1], 16)
    import resource
    soft, _ = resource.getrlimit(resource.RLIMIT_RTPRIO)
    return bool(caps & (1 << 23)) or soft == resource.RLIM_INFINITY or soft >= 7


def _state_of(pid):
    """What a stuck child is doing, from /proc (its threads' states and kernel wait channels)."""
    lines = []
    for tid in sorted(os.listdir('/proc/%d/task' % pid)):
        try:
            with open('/proc/%d/task/%s/stat' % (pid, tid)) as f:
                state = f.read().rsplit(')', 1)[1].split()[0]
            with open('/proc/%d/task/%s/wchan' % (pid, tid)) as f:
                lines.append('%s %s %s' % (tid, state, f.read()))
        except OSError:
            pass
    return '; '.join(lines)


def run_child(prefix=(), python=sys.executable):
    child = subprocess.Popen(list(prefix) + [python, '-c', CHILD], stdout=subprocess.PIPE, cwd='/',
                             stderr=subprocess.PIPE, text=True, env={'PATH': '/usr/bin:/bin'})
    try:
        out, err = child.communicate(timeout=30)
    except subprocess.TimeoutExpired:   # a child stuck on a busy machine: say where it was stuck
        state = _state_of(child.pid)
        child.kill()
        out, err = child.communicate()
        raise AssertionError('child not done in 30 s; threads (tid state wchan): %s; stdout %r; stderr %r'
                             % (state, out, err))
    assert child.returncode == 0, err
    outcome = json.loads(out)
    assert len(outcome['threads']) >= 4, outcome   # the main thread and the three workers, alive throughout
    return outcome


def test_every_thread_or_none():
    outcome = run_child()
    if may_use_realtime():
        assert outcome.get('switched') == 4, outcome          # the main thread and the three workers
        assert all(p == ['SCHED_RR', 7] for p in outcome['threads']), outcome
        assert outcome['started_later'] == ['SCHED_RR', 7]    # inherited from its creator
    else:
        assert outcome.get('refused') == 1, outcome            # EPERM
        assert all(p == ['SCHED_OTHER', 0] for p in outcome['threads']), outcome


ENDED_CHILD = REALTIME_SOURCE + r'''
import json, os, tempfile
# this process's threads, plus one that ended between the listing and the switch (no such task)
tasks = tempfile.mkdtemp()
for tid in os.listdir('/proc/self/task') + ['2147483646']:
    open(os.path.join(tasks, tid), 'w').close()
try:
    outcome = {'switched': use_round_robin(7, tasks_dir=tasks)}
except OSError as error:
    outcome = {'refused': error.errno}
print(json.dumps(outcome))
'''


@pytest.mark.skipif(not may_use_realtime(), reason='needs CAP_SYS_NICE or an rtprio limit')
def test_a_thread_that_ended_meanwhile_is_skipped():
    # else "~realtime_priority 10 not applied (No such process)": the whole server left normally
    # scheduled because one of rospy's short-lived threads ended during the switch
    child = subprocess.run([sys.executable, '-c', ENDED_CHILD], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True, cwd='/', env={'PATH': '/usr/bin:/bin'}, timeout=30)
    assert child.returncode == 0, child.stderr
    assert json.loads(child.stdout) == {'switched': 1}


def test_priority_out_of_range():
    for bad in (0, 100, -1):
        with pytest.raises(ValueError):
            use_round_robin(bad)


@pytest.mark.skipif(os.geteuid() != 0, reason='dropping to an unprivileged user needs root')
def test_refused_without_the_right_and_nothing_left_switched():
    # as nobody, with every capability dropped and the default rtprio limit of 0
    outcome = run_child(['setpriv', '--reuid=65534', '--regid=65534', '--clear-groups', '--inh-caps=-all',
                         '--bounding-set=-all'], python='/usr/bin/python3')
    assert outcome.get('refused') == 1, outcome
    assert all(p == ['SCHED_OTHER', 0] for p in outcome['threads']), outcome
    assert outcome['started_later'] == ['SCHED_OTHER', 0]


def test_freeze_set_up_takes_the_imports_out_of_the_collectors_view():
    child = ('import gc, rospy, actionlib, numpy\n'
             'from tutorial_controller.ros1.node import freeze_set_up\n'
             'assert gc.get_freeze_count() == 0\n'
             'freeze_set_up()\n'
             'print(gc.get_freeze_count(), sum(gc.get_count()))\n')
    result = subprocess.run([sys.executable, '-c', child], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    frozen, tracked = (int(n) for n in result.stdout.split())
    assert frozen > 20000 and tracked < 100, result.stdout   # rospy + numpy: tens of thousands of objects
