"""Every launch file loads with its default args, as `roslaunch-check` would check it (CMakeLists.txt's
roslaunch_add_file_check only runs under catkin's run_tests): its includes, args, params files, and the
packages and executables of its nodes exist. Needs the built workspace (tools/env.sh), no master."""
import glob
import os

import pytest
import roslaunch.rlutil

LAUNCH_DIR = os.path.join(os.path.dirname(__file__), '..', '..', 'launch')


@pytest.mark.parametrize('path', sorted(glob.glob(os.path.join(LAUNCH_DIR, '*.launch'))), ids=os.path.basename)
def test_launch_file_loads(path):
    assert roslaunch.rlutil.check_roslaunch(path) is None


def test_the_check_finds_a_missing_node_package(tmp_path):
    broken = tmp_path / 'broken.launch'
    broken.write_text('<launch><node pkg="no_such_package_here" type="x" name="x"/></launch>')
    assert 'no_such_package_here' in (roslaunch.rlutil.check_roslaunch(str(broken)) or '')


# The ROS 2 launcher reads its arguments from the same files: every argument of a scenario's file is either
# one the launcher hands on to a node or a ROS-1-only one it refuses by name.
class Recording(dict):
    def __getitem__(self, name):
        self.read.add(name)
        return dict.__getitem__(self, name)


@pytest.mark.parametrize('scenario', ['tutorial', 'fuzzycontrol', 'air2'])
def test_the_ros2_launcher_uses_every_argument_of_its_launch_file(scenario):
    import xml.etree.ElementTree as ElementTree
    from tutorial_controller.ros2 import launch
    _, spec, build = launch.SCENARIOS[scenario]
    in_file = [arg.get('name') for arg in
               ElementTree.parse(os.path.join(LAUNCH_DIR, scenario + '.launch')).getroot().findall('arg')]
    assert sorted(spec) == sorted(name for name in in_file if name not in launch.ROS1_ONLY)
    values = Recording(launch.arguments(scenario, []))
    values.read = set()
    assert build(values)
    unused = set(spec) - values.read - {'output'}    # output: the launcher's own (main)
    assert not unused, '%s.launch arguments the ROS 2 launcher takes and hands to no node: %s' % (
        scenario, sorted(unused))


def test_every_ros1_only_argument_is_in_a_launch_file():
    import xml.etree.ElementTree as ElementTree
    from tutorial_controller.ros2 import launch
    names = {arg.get('name') for scenario in ('tutorial', 'fuzzycontrol', 'air2')
             for arg in ElementTree.parse(os.path.join(LAUNCH_DIR, scenario + '.launch')).getroot().findall('arg')}
    assert set(launch.ROS1_ONLY) - names == set()


def test_the_ros2_launcher_resolves_the_substitutions_as_roslaunch(monkeypatch):
    from tutorial_controller.fuzzy import package_definition_path
    from tutorial_controller.ros2 import launch
    monkeypatch.setenv('HOME', '/home/someone')
    assert launch._substituted('$(find tutorial_controller)/config/fuzzy/servo.yaml') == package_definition_path()
    assert launch._substituted('$(env HOME)/.ros/x.bag') == '/home/someone/.ros/x.bag'
    with pytest.raises(launch.LaunchError):
        launch._substituted('$(arg gui)')
    assert launch.SCENARIOS['fuzzycontrol'][1]['definition'][0] == package_definition_path()
    assert launch.included_values('tutorial.launch')['command_mode'] == 'velocity'


# --- the ROS 2 params files: the ROS 1 launch files' configuration --------------------------------------
ROS2_SCENARIOS = {'tutorial': 'tutorial.launch', 'fuzzycontrol': 'fuzzycontrol.launch', 'air2': 'air2.launch'}
# what roslaunch sets that is no ROS 2 node's parameter: rospy's own, or a robot model for rviz
NOT_ROS2 = ('transport_tuning', 'robot_description', 'tf_prefix')


def ros1_configuration(scenario):
    """What roslaunch gives the scenario's nodes that run on ROS 2, as a ROS 2 params file's document: each
    node's private parameters under ``/**/<node>``; ROS 1's global ``/use_sim_time`` for each node the ROS 2
    launcher gives it (the clients need no /clock); the fuzzy definition that is the package's own as the
    node's default ''."""
    import roslaunch.config
    from tutorial_controller.fuzzy import package_definition_path
    from tutorial_controller.ros2 import launch
    config = roslaunch.config.load_config_default([os.path.join(LAUNCH_DIR, ROS2_SCENARIOS[scenario])], None,
                                                  verbose=False)
    launcher = launch.scenario_params(scenario)
    document = {}
    for node in config.nodes:
        prefix = '%s/%s/' % (node.namespace.rstrip('/'), node.name)
        values = {}
        for name, param in config.params.items():   # roslaunch's gains/linear/wheel: a params file nests it
            if name.startswith(prefix) and name[len(prefix):] not in NOT_ROS2:
                *path, leaf = name[len(prefix):].split('/')
                place = values
                for part in path:
                    place = place.setdefault(part, {})
                place[leaf] = param.value
        key = '/**/%s' % node.name
        if key not in launcher:
            continue
        if 'use_sim_time' in launcher[key]['ros__parameters']:
            values['use_sim_time'] = config.params['/use_sim_time'].value
        if os.path.realpath(values.get('definition', '')) == os.path.realpath(package_definition_path()):
            values['definition'] = ''
        document[key] = {'ros__parameters': dict(sorted(values.items()))}
    return document


@pytest.mark.parametrize('scenario', sorted(ROS2_SCENARIOS))
def test_the_ros2_params_file_is_the_ros1_launch_files_configuration(scenario):
    import yaml
    from tutorial_controller.ros2 import launch, params_file
    with open(launch.params_file_of(scenario)) as stream:
        shipped = yaml.safe_load(stream)
    expected = ros1_configuration(scenario)
    assert shipped == expected, 'config/ros2/%s.yaml should be:\n%s' % (
        scenario, yaml.safe_dump(expected, default_flow_style=False, sort_keys=False))
    # and the launcher's own reading of the launch file agrees with it (it passes -p only for what differs)
    flat = params_file.load(launch.params_file_of(scenario))
    for key, section in launch.scenario_params(scenario).items():
        for name, value in params_file._flat(section['ros__parameters'], '', 'launcher', key).items():
            assert flat[key][name] == value, (key, name, flat[key][name], value)


def test_the_launcher_passes_the_params_files_and_only_the_arguments_given():
    from tutorial_controller.ros2 import launch
    nodes = {node.name: node for node in launch.with_params_files('tutorial', launch.arguments('tutorial', []))}
    assert all(node.params == {} for node in nodes.values()), nodes
    assert nodes['servo_sim'].params_files == (launch.params_file_of('tutorial'),)
    nodes = {node.name: node for node in launch.with_params_files(
        'tutorial', launch.arguments('tutorial', ['rate:=50', 'params_file:=config/ros2/air2.yaml']))}
    assert nodes['TutorialServer'].params == {'rate': '50'} and nodes['servo_sim'].params == {}
    assert nodes['servo_sim'].params_files[1] == os.path.abspath('config/ros2/air2.yaml')
    command = launch.command(nodes['TutorialServer'])
    assert command[command.index('--params-file') + 1] == launch.params_file_of('tutorial')
    assert command[-2:] == ['-p', 'rate:=50'] and command.count('--params-file') == 2


@pytest.mark.parametrize('text, message', [
    ('servo_sim:\n  rate: 5\n', 'servo_sim: expected "ros__parameters:" and the parameters under it'),
    ('servo_sim:\n  ros__parameters:\n    rate: [1\n', 'not YAML: '),
    ('- a\n- b\n', 'expected node names at the top, each with ros__parameters:'),
    ('/**/servo_sim:\n  ros__parameters:\n    position_limits: [1, 2.5]\n',
     '/**/servo_sim: position_limits: a list of one type, got [1, 2.5]'),
])
def test_a_bad_params_file_is_named_with_what_is_wrong(tmp_path, text, message):
    from tutorial_controller.ros2 import launch, params_file
    path = tmp_path / 'bad.yaml'
    path.write_text(text)
    with pytest.raises(params_file.ParamsFileError) as error:
        params_file.load(str(path))
    assert str(error.value).startswith(str(path) + ': ') and message in str(error.value)
    with pytest.raises(launch.LaunchError) as error:
        launch.arguments('tutorial', ['params_file:=%s' % path])
    assert message in str(error.value)


def test_params_file_node_names_match_as_rcl_matches_them():
    from tutorial_controller.ros2.params_file import matches, paths, source
    assert matches('/**', '/air2/air2_sim') and matches('/**/air2_sim', '/air2/air2_sim')
    assert matches('/**/air2_sim', '/air2_sim') and matches('servo_sim', '/servo_sim')
    assert not matches('servo_sim', '/air2/servo_sim') and not matches('/**/air2_sim', '/air2/air2_simx')
    assert matches('/air2/*', '/air2/air2_sim') and not matches('/air2/*', '/other/air2_sim')
    argv = ['node', 'pid', '--ros-args', '-p', 'x:=1', '--params-file', 'a.yaml', '--params-file', 'b.yaml']
    assert paths(argv) == ['a.yaml', 'b.yaml'] and paths(['node', '--params-file', 'a.yaml']) == []
    assert source(argv, '/servo_sim', 'rate') is None    # neither file exists
