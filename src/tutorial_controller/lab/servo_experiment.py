"""The servo experiment, once: the chapter's set-points and holds, the convergence and settling bands, and
how to tell that a freshly launched simulator is running (readiness). The demo, the benches and the
rostests import it from here.
"""
import threading

from tutorial_controller.lab.processes import wait_until
from tutorial_controller.lab.step_compare import PID_HOLD_S, PID_SETPOINTS   # the chapter's steps

EXPERIMENTS = [
    ('pid', 'tutorial.launch', PID_SETPOINTS, PID_HOLD_S),
    ('fuzzy', 'fuzzycontrol.launch', PID_SETPOINTS, PID_HOLD_S),   # the chapter's Fig. 20, same steps
]
READY_S = 0.5             # simulated s the simulator runs before the first setpoint
SETTLING_BAND = 0.05      # settling band: 5 % of the step ...
SETTLING_MIN_BAND = 0.02  # ... and at least 0.02 rad


# rad: |steady-state error| that counts as converged after a hold, whatever the step (a relative 5 % of
# the 3 rad step would be 0.15 rad). The chapter's PID on the velocity servo still carries 0.063 rad of
# integral overshoot 10 s after that step (its slow mode: 14 s with kp 1.5, ki 0.1); the fuzzy, 0.01.
CONVERGED_BAND = 0.07


def converged(metrics):
    """Steady-state error within CONVERGED_BAND, absolute."""
    return abs(metrics['steady_state_error']) <= CONVERGED_BAND


class EncoderWatch(object):
    """Watches /sensor/encoder/servo to tell when a freshly launched simulator is running."""

    def __init__(self):
        import rospy
        from sensor_msgs.msg import JointState
        self._lock = threading.Lock()
        self._first = self._last = None
        self._sub = rospy.Subscriber('/sensor/encoder/servo', JointState, self._on_reading, queue_size=10)

    def _on_reading(self, msg):
        with self._lock:
            self._last = msg.header.stamp.to_sec()
            if self._first is None:
                self._first = self._last

    def wait_running(self, seconds, timeout):
        """True once readings have spanned ``seconds`` of simulated time (within ``timeout`` wall s)."""
        def running():
            with self._lock:
                return self._first is not None and self._last - self._first >= seconds
        return wait_until(running, timeout)

    def close(self):
        self._sub.unregister()
