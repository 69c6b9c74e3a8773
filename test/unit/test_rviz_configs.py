"""The RViz views (config/rviz/*.rviz) name the frames, topics and descriptions the nodes really use:
a renamed frame or topic would leave a display empty without any error."""
import os
import xml.etree.ElementTree as ET

import yaml

from tutorial_controller.air2 import sim_node

ROOT = os.path.join(os.path.dirname(__file__), '..', '..')


def view(name):
    with open(os.path.join(ROOT, 'config', 'rviz', name)) as f:
        manager = yaml.safe_load(f)['Visualization Manager']
    displays = {d['Class']: d for d in manager['Displays']}
    return manager, displays


def urdf_root_link(name):
    robot = ET.parse(os.path.join(ROOT, 'urdf', name)).getroot()
    children = {j.find('child').get('link') for j in robot.iter('joint')}
    roots = [link.get('name') for link in robot.iter('link') if link.get('name') not in children]
    assert len(roots) == 1, roots
    return roots[0]


def launch_text(name):
    with open(os.path.join(ROOT, 'launch', name)) as f:
        return f.read()


def sim_default(name):
    return next(p.default for p in sim_node.NODE_PARAMS if p.name == name)


def test_air2_view_matches_the_simulator():
    manager, displays = view('air2.rviz')
    assert manager['Global Options']['Fixed Frame'] == sim_default('world_frame')
    assert manager['Views']['Current']['Target Frame'] == sim_default('base_frame') == urdf_root_link('air2.urdf')
    assert displays['rviz/Marker']['Marker Topic'] == sim_node.TANK_MARKER_TOPIC
    assert displays['rviz/Odometry']['Topic'] == sim_node.GROUND_TRUTH_TOPIC
    assert displays['rviz/RobotModel']['Robot Description'] == 'robot_description'
    launch = launch_text('air2_sim.launch')   # rviz runs in the robot's namespace, beside the description
    assert '<param name="robot_description" textfile="$(find tutorial_controller)/urdf/air2.urdf"/>' in launch
    assert 'config/rviz/air2.rviz' in launch


def test_servo_view_matches_the_simulator():
    manager, displays = view('servo.rviz')
    assert manager['Global Options']['Fixed Frame'] == urdf_root_link('servo.urdf')
    assert displays['rviz/RobotModel']['Robot Description'] == 'robot_description'
    launch = launch_text('servo_sim.launch')
    assert '<param name="robot_description" textfile="$(find tutorial_controller)/urdf/servo.urdf"/>' in launch
    assert '<remap from="joint_states" to="/sensor/encoder/servo"/>' in launch
    assert 'config/rviz/servo.rviz' in launch


def test_every_launch_with_a_view_passes_the_rviz_arg_on():
    for name in ('tutorial.launch', 'fuzzycontrol.launch', 'air2.launch'):
        assert '<arg name="rviz" value="$(arg rviz)"/>' in launch_text(name), name
