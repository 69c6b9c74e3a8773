"""The servo experiment, once: the chapter's set-points and holds, the convergence and settling bands, and
how to tell that a freshly launched simulator is running (readiness). The demo, the benches and the
rostests import it from here.
"""
import threading

from tutorial_controller.lab.processes import wait_until

PID_SETPOINTS = (1.0, -1.0, 2.0, 0.5)   # rad: four steps, as in the chapter's Fig. 11
PID_HOLD_S = 10.0                         # simulated s per setpoint
EXPERIMENTS = [
    ('pid', 'tutorial.launch', PID_SETPOINTS, PID_HOLD_S),
    ('fuzzy', 'fuzzycontrol.launch', PID_SETPOINTS, PID_HOLD_S),   # the chapter's Fig. 20, same steps
]
READY_S = 0.5             # simulated s the simulator runs before the first setpoint
SETTLING_BAND = 0.05      # settling band: 5 % of the step ...
SETTLING_MIN_BAND = 0.02  # ... and at least 0.02 rad


def converged(metrics):
    """The demo's (loose) bound: steady-state error within 5 % of the step, at least 0.03 rad."""
    return abs(metrics['steady_state_error']) <= max(0.05 * abs(metrics['step']), 0.03)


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
