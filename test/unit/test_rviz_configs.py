"""The RViz views (config/rviz/*.rviz) name the frames, topics and descriptions the nodes really use:
a renamed frame or topic would leave a display empty without any error. The launch side is what roslaunch
would start (its own loader, with rviz:=true), not the XML's text."""
import os
import xml.etree.ElementTree as ET

import yaml

from tutorial_controller.ros1.air2 import sim_node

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


def launched(name, *args):
    """What roslaunch would start from launch/``name`` with ``args`` ('rviz:=true'): its ROSLaunchConfig."""
    import roslaunch.config
    return roslaunch.config.load_config_default([(os.path.join(ROOT, 'launch', name), list(args))], None)


def rviz_node(config):
    nodes = [n for n in config.nodes if n.package == 'rviz' and n.type == 'rviz']
    assert len(nodes) == 1, [n.name for n in config.nodes]
    return nodes[0]


def urdf_text(name):
    with open(os.path.join(ROOT, 'urdf', name)) as f:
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
    config = launched('air2_sim.launch', 'rviz:=true')   # rviz in the robot's namespace, beside the description
    rviz = rviz_node(config)
    assert rviz.args.split()[-1].endswith('config/rviz/air2.rviz') and os.path.isfile(rviz.args.split()[-1])
    assert config.params[rviz.namespace + 'robot_description'].value == urdf_text('air2.urdf')
    assert not [n for n in launched('air2_sim.launch').nodes if n.package == 'rviz']   # opt-in


def test_servo_view_matches_the_simulator():
    manager, displays = view('servo.rviz')
    assert manager['Global Options']['Fixed Frame'] == urdf_root_link('servo.urdf')
    assert displays['rviz/RobotModel']['Robot Description'] == 'robot_description'
    config = launched('servo_sim.launch', 'rviz:=true')
    rviz = rviz_node(config)
    assert rviz.args.split()[-1].endswith('config/rviz/servo.rviz') and os.path.isfile(rviz.args.split()[-1])
    assert config.params[rviz.namespace + 'robot_description'].value == urdf_text('servo.urdf')
    # the joint's TF comes from the simulator's encoder
    publisher = next(n for n in config.nodes if n.package == 'robot_state_publisher')
    assert ['joint_states', '/sensor/encoder/servo'] in [list(r) for r in publisher.remap_args]


def test_every_launch_with_a_view_passes_the_rviz_arg_on():
    for name, view in (('tutorial.launch', 'servo.rviz'), ('fuzzycontrol.launch', 'servo.rviz'),
                       ('air2.launch', 'air2.rviz')):
        assert rviz_node(launched(name, 'rviz:=true')).args.endswith(view), name
