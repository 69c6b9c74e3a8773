"""The Param specs as ROS 2 parameters (``ros2.params``) on a real rclpy node: descriptors with types,
ranges and choices, the spec's conversions at start-up, and every later change judged by the spec."""
import math

import pytest
from rcl_interfaces.msg import ParameterType
from rclpy.parameter import Parameter

from tutorial_controller import params as P
from tutorial_controller.ros2.params import declare
from tutorial_controller.servo.simulation import PARAMS as SIM_PARAMS

SPECS = [P.Param('rate', 100.0, float, P.positive, 'readings per s'),
         P.Param('priority', 0, int, P.within(0, 99), 'SCHED_RR priority'),
         P.Param('mode', 'velocity', str, P.one_of('position', 'velocity'), 'what a command means'),
         P.Param('gain', 1.5, float, P.non_negative, 'a gain'),
         P.Param('limits', [-1.0, 1.0], list, P.ordered_pair, 'low, high')]


@pytest.fixture
def make_node(rclpy_context):
    made = []

    def make(**overrides):
        node = rclpy_context.create_node('params_test_%d' % len(made), automatically_declare_parameters_from_overrides=False,
                                         parameter_overrides=[Parameter(k, value=v) for k, v in overrides.items()])
        made.append(node)
        return node
    yield make
    for node in made:
        node.destroy_node()


def test_descriptors_carry_type_range_and_choices(make_node):
    node = make_node()
    values = declare(node, SPECS, dynamic=('gain',))
    assert values == {'rate': 100.0, 'priority': 0, 'mode': 'velocity', 'gain': 1.5, 'limits': [-1.0, 1.0]}
    rate, priority, mode, gain, limits = node.describe_parameters([s.name for s in SPECS])
    assert rate.type == ParameterType.PARAMETER_DOUBLE and rate.read_only and rate.description == 'readings per s'
    assert (rate.floating_point_range[0].from_value, rate.floating_point_range[0].to_value) == (0.0, math.inf)
    assert (priority.integer_range[0].from_value, priority.integer_range[0].to_value) == (0, 99)
    assert mode.type == ParameterType.PARAMETER_STRING and mode.additional_constraints == 'one of: position, velocity'
    assert not gain.read_only and limits.type == ParameterType.PARAMETER_DOUBLE_ARRAY


def test_start_up_values_are_converted_and_judged_by_the_spec(make_node):
    assert declare(make_node(rate=250), SPECS)['rate'] == 250.0          # an integer for a float, as on ROS 1
    assert declare(make_node(mode='position'), SPECS)['mode'] == 'position'
    with pytest.raises(P.ParamError, match=r"^~mode = 'sideways': must be one of position, velocity$"):
        declare(make_node(mode='sideways'), SPECS)
    with pytest.raises(P.ParamError, match=r'^~rate = 0.0: must be > 0$'):   # inside the range, refused by the check
        declare(make_node(rate=0.0), SPECS)
    with pytest.raises(P.ParamError, match=r'^~priority = 120: must be within \[0, 99\]$'):
        declare(make_node(priority=120), SPECS)
    with pytest.raises(P.ParamError, match=r'^~limits = \[1.0, -1.0\]: must be \[low, high\]'):
        declare(make_node(limits=[1.0, -1.0]), SPECS)


def test_later_changes_are_judged_by_the_spec(make_node):
    node = make_node()
    declare(node, SPECS, dynamic=('gain',))
    assert node.set_parameters([Parameter('gain', value=2.5)])[0].successful
    refused = node.set_parameters([Parameter('gain', value=-1.0)])[0]
    assert not refused.successful and node.get_parameter('gain').value == 2.5
    assert not node.set_parameters([Parameter('rate', value=50.0)])[0].successful      # read-only


def test_every_simulator_spec_has_a_descriptor(make_node):
    node = make_node()
    values = declare(node, SIM_PARAMS)
    assert values == P.validate(SIM_PARAMS, {})      # the same defaults as the rospy node
