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
