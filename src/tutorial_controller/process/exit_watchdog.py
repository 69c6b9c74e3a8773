"""The bounded exit after a stop signal (no rospy, no rclpy): ``start(deadline, signum)`` starts a watchdog
thread on the wall clock; if the process has not exited ``deadline`` s later, it names what the main thread
is stuck in on stderr and exits at once with status 1. A clean stop never waits for it.

``bound_on_signals(deadline)`` starts it from SIGINT and SIGTERM, then calls the Python handler it replaced
(rospy's, which sets its shutdown flag): a thread stuck in a write to a peer across a cut link, or a
middleware that cannot unregister, must not keep a node alive.
"""
import os
import signal
import sys
import threading
import time
import traceback


def bound_on_signals(deadline):
    for signum in (signal.SIGINT, signal.SIGTERM):
        previous = signal.getsignal(signum)

        def handler(sig, frame, previous=previous):
            start(deadline, sig)
            if callable(previous):
                previous(sig, frame)
        signal.signal(signum, handler)


def start(deadline, signum):
    thread = threading.Thread(target=_exit_after, args=(deadline, signum), name='exit watchdog', daemon=True)
    thread.start()


def _exit_after(deadline, signum):
    time.sleep(deadline)
    frame = sys._current_frames().get(threading.main_thread().ident)
    where = ''.join(traceback.format_stack(frame, limit=3)).strip() if frame is not None else '?'
    sys.stderr.write('%s: not stopped %g s after signal %d; exiting now. Main thread at:\n%s\n'
                     % (os.path.basename(sys.argv[0]), deadline, signum, where))
    sys.stderr.flush()
    os._exit(1)
