"""Real-time scheduling of a process's threads (Linux ``SCHED_RR``), with no rospy.

A control loop that shares two cores with the clients flooding it waits for the CPU like any other
process: at normal priority the kernel's run queue sets part of its lateness (the goal flood's figures
at both priorities: docs/benchmarks.md). Under ``SCHED_RR`` the server's threads run as soon as they are
woken, ahead of every normally scheduled process; the kernel's real-time throttling
(``/proc/sys/kernel/sched_rt_runtime_us``, 95 % by default) still leaves the rest of the machine its
share if a bug made one spin. Every thread of the process is switched, not only the
control thread: the threads share Python's GIL, and a normally scheduled thread holding it would keep a
real-time one waiting (priority inversion); threads started later inherit the policy from their creator.
Needs ``CAP_SYS_NICE`` (root) or an ``rtprio`` limit (``/etc/security/limits.conf``), as every real-time
ROS set-up does.
"""
import os

PRIORITY_MAX = 99


def use_round_robin(priority, tasks_dir='/proc/self/task'):
    """Puts every thread of this process (the entries of ``tasks_dir``) on ``SCHED_RR`` at ``priority``
    (1-99). Returns the number of threads switched; raises OSError (EPERM without the right) after
    putting back the ones it had switched, so that the process is never half real-time."""
    if not 1 <= int(priority) <= PRIORITY_MAX:
        raise ValueError('a SCHED_RR priority is within [1, %d], not %r' % (PRIORITY_MAX, priority))
    param = os.sched_param(int(priority))
    switched = []
    try:
        for name in sorted(os.listdir(tasks_dir)):
            tid = int(name)
            try:
                before = os.sched_getscheduler(tid), os.sched_getparam(tid)
                os.sched_setscheduler(tid, os.SCHED_RR, param)
            except ProcessLookupError:   # a thread that ended meanwhile (rospy starts and ends threads)
                continue
            switched.append((tid, before))
    except OSError:
        for tid, (policy, old) in switched:
            try:
                os.sched_setscheduler(tid, policy, old)
            except OSError:
                pass
        raise
    return len(switched)


def policy_of(tid=0):
    """('SCHED_RR', priority) / ('SCHED_OTHER', 0) ... of a thread (0: the calling one)."""
    names = {os.SCHED_OTHER: 'SCHED_OTHER', os.SCHED_FIFO: 'SCHED_FIFO', os.SCHED_RR: 'SCHED_RR',
             os.SCHED_BATCH: 'SCHED_BATCH', os.SCHED_IDLE: 'SCHED_IDLE'}
    return names.get(os.sched_getscheduler(tid), 'unknown'), os.sched_getparam(tid).sched_priority
