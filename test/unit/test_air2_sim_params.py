"""The AIR-2 simulator node's parameters: valid defaults, the topic rates the shipped launch delivers,
every launched param one the node reads, bad values refused."""
import os

import pytest

from tutorial_controller import params as P
from tutorial_controller.ros1.air2 import odometry_node, sim_node
from tutorial_controller.sim.clock import Schedule


def test_defaults_are_valid_and_names_unique():
    for specs in (sim_node.PARAMS, odometry_node.PARAMS):
        names = [p.name for p in specs]
        assert len(names) == len(set(names))
        P.validate(specs, {})


LAUNCH = os.path.join(os.path.dirname(__file__), '..', '..', 'launch', 'air2_sim.launch')


def launched_params(node='/air2/air2_sim/', *args):
    """The private params roslaunch would give ``node`` from air2_sim.launch (its own loader)."""
    import roslaunch.config
    config = roslaunch.config.load_config_default([(LAUNCH, list(args))], None)
    return {key[len(node):]: p.value for key, p in config.params.items() if key.startswith(node)}


def test_rates_divide_the_physics_rate_exactly():
    """A rate that is not a whole number of physics steps is delivered as another rate (with a warning):
    the defaults and what the shipped launch sets must all be exact."""
    for raw in ({}, launched_params()):
        cfg = P.validate(sim_node.PARAMS, raw)
        step = 1.0 / cfg['physics_rate']
        rates = [name for name in cfg if name.endswith('_rate')]
        assert {'joint_state_rate', 'imu_rate', 'ground_truth_rate', 'clock_rate'} <= set(rates)
        for name in rates:
            assert Schedule(cfg[name], step).rate_hz == pytest.approx(cfg[name]), (name, cfg[name])
    # and the check bites: 300 Hz readings from 200 Hz physics come out at 200 Hz
    assert Schedule(300.0, 1.0 / 200.0).rate_hz != pytest.approx(300.0)


def test_every_launched_param_is_one_the_nodes_read():
    """A param the launch sets that the node does not read is silently ignored (a typo, a rename). The
    odometry loads the whole shared config/air2.yaml for its geometry: the rest of that file is the
    simulator's, and must be a simulator param."""
    import yaml
    with open(os.path.join(os.path.dirname(LAUNCH), '..', 'config', 'air2.yaml')) as f:
        shared = set(yaml.safe_load(f))
    sim_names = {p.name for p in sim_node.PARAMS}
    assert shared <= sim_names, shared - sim_names
    for node, specs, shared_ok in (('/air2/air2_sim/', sim_node.PARAMS, set()),
                                   ('/air2/air2_odometry/', odometry_node.PARAMS, shared)):
        launched = launched_params(node)
        assert launched, node
        assert set(launched) - {p.name for p in specs} - shared_ok == set(), node
        P.validate(specs, {k: v for k, v in launched.items() if k not in shared_ok - {p.name for p in specs}})


def test_the_odometry_docstring_names_every_param():
    # written by hand (the simulator's is generated from PARAMS, so checking it could not fail)
    for spec in odometry_node.PARAMS:
        assert '``~%s``' % spec.name in odometry_node.__doc__


@pytest.mark.parametrize('name, value', [('imu_gyro_noise', -0.1), ('physics_rate', 0.0), ('adhesion', 'yes'),
                                         ('start_latitude', 95.0), ('tank_radius', float('nan'))])
def test_nonsense_is_refused_with_the_name(name, value):
    with pytest.raises(P.ParamError, match='~' + name):
        P.validate(sim_node.PARAMS, {name: value})
