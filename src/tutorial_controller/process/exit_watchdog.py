"""The bounded exit (no rospy, no rclpy): one watchdog thread per process, on the wall clock, armed for one
stage of the stop at a time; if the process has not exited when the stage's time is up, it names what the
main thread is in on stderr and exits at once. A clean stop never waits for it.

- ``start(deadline, signum)``: a stop signal came; the node's own stop (its loop ended, the goals' ends and
  the safe command sent, its last lines said) must be done within ``deadline`` s, else exit status 1.
- ``bound_teardown(deadline, status)``: the node's own stop is done and the middleware's teardown begins
  (rclpy destroying its DDS entities, which took seconds on a busy machine); it is given ``deadline`` s,
  then the process exits with the ``status`` it was going to end with, the line saying the teardown was
  cut short (the peers drop the node when its DDS lease runs out instead of at once).
- ``bound_on_signals(deadline)``: ``start`` from SIGINT and SIGTERM, then the Python handler it replaced
  (rospy's, which sets its shutdown flag): a thread stuck in a write to a peer across a cut link, or a
  middleware that cannot unregister, must not keep a node alive.
"""
import os
import signal
import sys
import threading
import time
import traceback


class ExitWatchdog(object):
    """The watchdog thread and the stage it is armed for: when it is up (monotonic s), the exit status and
    the line's text. Arming again replaces the stage."""

    def __init__(self):
        self._changed = threading.Condition()
        self._due = self._status = self._text = None
        self._thread = None

    def arm(self, seconds, status, text):
        with self._changed:
            self._due, self._status, self._text = time.monotonic() + seconds, status, text
            if self._thread is None:
                self._thread = threading.Thread(target=self._watch, name='exit watchdog', daemon=True)
                self._thread.start()
            self._changed.notify_all()

    def _watch(self):
        with self._changed:
            while time.monotonic() < self._due:
                self._changed.wait(self._due - time.monotonic())
            status, text = self._status, self._text
        frame = sys._current_frames().get(threading.main_thread().ident)
        where = ''.join(traceback.format_stack(frame, limit=3)).strip() if frame is not None else '?'
        sys.stderr.write('%s: %s. Main thread at:\n%s\n' % (os.path.basename(sys.argv[0]), text, where))
        sys.stderr.flush()
        os._exit(status)


WATCHDOG = ExitWatchdog()   # one per process, as signal handlers are


def start(deadline, signum):
    WATCHDOG.arm(deadline, 1, 'not stopped %g s after signal %d; exiting now' % (deadline, signum))


def bound_teardown(deadline, status=0):
    WATCHDOG.arm(deadline, status, 'middleware teardown not done in %g s; exiting without it (status %d)'
                 % (deadline, status))


def bound_on_signals(deadline):
    for signum in (signal.SIGINT, signal.SIGTERM):
        previous = signal.getsignal(signum)

        def handler(sig, frame, previous=previous):
            start(deadline, sig)
            if callable(previous):
                previous(sig, frame)
        signal.signal(signum, handler)
