"""Node FuzzyServer: the chapter's fuzzy servo controller, action ``fuzzy_control`` (FuzzyControl.action).

The generic ``ServoActionServer`` (the same goals, feedback, /control/error, tolerance/settle and
bad-input handling as the PID server) runs the ``IncrementalFuzzyLaw`` on a controller compiled from a
definition file (config/fuzzy/servo.yaml by default; QtFuzzyLite's ``.fll``, MATLAB's ``.fis`` and IEC
61131-7 ``.fcl`` work too). The law's output is the servo's target angle, so
``~command_mode`` defaults to position here (on velocity commands it does not converge cleanly).

:ROS Parameters:
    ``~definition`` (str, ''): path of the fuzzy definition, by its extension: YAML (.yaml/.yml), fuzzylite
    FLL (.fll, as QtFuzzyLite saves it), MATLAB FIS (.fis) or IEC 61131-7 FCL (.fcl); '' = the package's config/fuzzy/servo.yaml. A file the engine cannot run is
    refused at start with one message naming the feature and its line (the node exits, status 2).
    ``~out_of_range`` (str, 'zero'): 'zero' (an input outside its range fires nothing: fuzzylite, the
    original) or 'clamp' (the input is clamped to the range: scikit-fuzzy).
    ``~gain`` (float, the definition's law.gain: 1/90): ``u += out * gain``.
    ``~output_min`` / ``~output_max`` (float, the definition's law.limits: -pi / pi): clamp of ``u``.
    Plus every ``ros1.servo.server.SERVO_PARAMS`` entry (``~rate``, ``~liveness_timeout``, ``~realtime_priority``, ``~transport_tuning``, ``~joint_name``, ``~command_mode``
    (default 'position' here), ``~position_limits``, ``~sensor_timeout``, ``~goal_tolerance``, ``~settle_time``).

Topics: see ``ros1.servo.server`` (/sensor/encoder/servo in; /motor/servo, /control/error out). The params and
the law are ``servo.fuzzy_settings``', which the rclpy node shares.
"""
import rospy

from tutorial_controller.msg import FuzzyControlAction
from tutorial_controller.ros1.node import read_private, run_node
from tutorial_controller.ros1.servo.server import SERVO_PARAMS, ServoActionServer
from tutorial_controller.servo import fuzzy_settings
from tutorial_controller.servo.fuzzy_settings import make_law, position_warning, ready_text


def load_settings(read=read_private):
    """(definition, settings) from the node's private params; ParamError on anything unusable."""
    return fuzzy_settings.load_settings(read, SERVO_PARAMS)


def make_server():
    definition, settings = load_settings()
    law = make_law(definition, settings)
    warning = position_warning(settings)
    if warning:
        rospy.logwarn('%s: %s', rospy.get_name(), warning)
    server = ServoActionServer('fuzzy_control', FuzzyControlAction, law, settings)
    server.start()
    rospy.loginfo('%s: %s', rospy.get_name(), ready_text(definition, settings))
    return server


def main():
    run_node('FuzzyServer', make_server)
