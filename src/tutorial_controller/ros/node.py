"""Node start-up, the same for every node of the package: private parameters read once and validated
(``read_private``), and one answer to nonsense (``bad_parameter``): one FATAL line naming the parameter,
then exit status ``BAD_PARAMETER_EXIT``.
"""
import sys

from tutorial_controller.params import validate

BAD_PARAMETER_EXIT = 2   # every node: a parameter it cannot run with (as for a command-line usage error)


def read_private(specs):
    """Reads every spec from the node's private namespace (``~name``) once and validates it."""
    import rospy
    raw = {spec.name: rospy.get_param('~' + spec.name, spec.default) for spec in specs}
    return validate(specs, raw)


def bad_parameter(error):
    """Ends the node for a parameter it cannot run with (``error``: a ParamError or ValueError)."""
    import rospy
    rospy.logfatal('%s: bad parameter: %s', rospy.get_name(), error)
    sys.exit(BAD_PARAMETER_EXIT)


def run_node(node_name, make, argv=None):
    """A node's whole ``main()``: init, ``make()`` (reads the params and builds the node; a ValueError,
    ParamError included, is a parameter it cannot run with: ``bad_parameter``), then spin until shutdown."""
    import rospy
    rospy.init_node(node_name, argv=argv if argv is not None else sys.argv)
    try:
        node = make()
    except ValueError as error:
        bad_parameter(error)
    rospy.spin()
    return node
