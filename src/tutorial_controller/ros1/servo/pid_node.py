"""Node TutorialServer: the chapter's PID ControllerServer, action ``pid_control`` (Tutorial.action).

The generic ``ServoActionServer`` runs the ``PidLaw``; this module reads and validates the PID's params
and lets dynamic_reconfigure (cfg/Pid.cfg) change kp, ki and kd at run time without a bump (the specs and
the change are ``servo.pid_params``', which the rclpy node shares).

:ROS Parameters:
    ``~kp`` (1.5), ``~ki`` (0.1), ``~kd`` (0.0): gains, each in [0, 100] (the reconfigure range).
    ``~output_min`` (-pi), ``~output_max`` (pi): command limits; the chapter clamps the integral to them too.
    ``~anti_windup`` ('clamp'): 'clamp' (chapter) | 'back_calculation' | 'conditional'.
    ``~tracking_gain`` (1.0): 1/s, back_calculation only.
    ``~derivative_on`` ('error'): 'error' (chapter) | 'measurement' (no derivative kick).
    ``~derivative_filter`` (0.0): s, derivative low-pass time constant; 0 = off.
    ``~gain_transfer_time`` (0.5): s, time constant over which a live gain change fades in; 0 = at once.
    Plus every ``ros1.servo.server.SERVO_PARAMS`` entry (``~rate``, ``~liveness_timeout``, ``~realtime_priority``, ``~transport_tuning``, ``~joint_name``, ``~command_mode``,
    ``~position_limits``, ``~sensor_timeout``, ``~goal_tolerance``, ``~settle_time``).

Topics: see ``ros1.servo.server``. Dynamic reconfigure: ``/TutorialServer/set_parameters`` (kp, ki, kd).
"""
import rospy
from dynamic_reconfigure.server import Server

from tutorial_controller.cfg import PidConfig
from tutorial_controller.msg import TutorialAction
from tutorial_controller.ros1.node import read_private, run_node
from tutorial_controller.ros1.servo.server import SERVO_PARAMS, ServoActionServer
from tutorial_controller.servo.pid_params import PID_PARAMS, check_output_limits, gains_text, make_law, retune


NODE_PARAMS = PID_PARAMS + SERVO_PARAMS


class PidServer(object):
    def __init__(self, settings):
        self.servo = ServoActionServer('pid_control', TutorialAction, make_law(settings), settings)
        self.servo.start()
        self._reconfigure = Server(PidConfig, self._on_reconfigure)

    def _on_reconfigure(self, config, level):
        """Takes new gains without a bump; a value the ~kp/~ki/~kd specs refuse (dynamic_reconfigure clamps
        to the bounds but lets NaN through) is refused with one error line, and the gains in force are
        reported back."""
        with self.servo.lock:
            law = self.servo.law
            changed, error = retune(law, {'kp': config.kp, 'ki': config.ki, 'kd': config.kd})
            if error is not None:
                rospy.logerr('%s: gains not changed: %s', rospy.get_name(), error)
                config.kp, config.ki, config.kd = law.kp, law.ki, law.kd
                return config
            if changed:
                rospy.loginfo('%s: %s', rospy.get_name(), gains_text(law))
        return config


def main():
    run_node('TutorialServer', lambda: PidServer(check_output_limits(read_private(NODE_PARAMS))))
