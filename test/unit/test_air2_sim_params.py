"""The AIR-2 simulator node's parameters: valid defaults, the topic rates they deliver, bad values refused."""
import pytest

from tutorial_controller import params as P
from tutorial_controller.air2 import odometry_node, sim_node
from tutorial_controller.sim_clock import Schedule


def test_defaults_are_valid_and_names_unique():
    for specs in (sim_node.PARAMS, odometry_node.PARAMS):
        names = [p.name for p in specs]
        assert len(names) == len(set(names))
        P.validate(specs, {})


def test_default_rates_divide_the_physics_rate_exactly():
    cfg = P.validate(sim_node.PARAMS, {})
    step = 1.0 / cfg['physics_rate']
    for name, wanted in (('joint_state', 50), ('imu', 100), ('ground_truth', 50), ('clock', 100)):
        assert cfg[name + '_rate'] == wanted
        assert Schedule(wanted, step).rate_hz == pytest.approx(wanted)


def test_every_param_is_in_the_docstring():
    for spec in sim_node.PARAMS:
        assert '``~%s``' % spec.name in sim_node.__doc__
    for spec in odometry_node.PARAMS:
        assert '``~%s``' % spec.name in odometry_node.__doc__


@pytest.mark.parametrize('name, value', [('imu_gyro_noise', -0.1), ('physics_rate', 0.0), ('adhesion', 'yes'),
                                         ('start_latitude', 95.0), ('tank_radius', float('nan'))])
def test_nonsense_is_refused_with_the_name(name, value):
    with pytest.raises(P.ParamError, match='~' + name):
        P.validate(sim_node.PARAMS, {name: value})
