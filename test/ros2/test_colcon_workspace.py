"""A ROS 2 workspace as a user has one: this repository in ``src/``, a plain ``colcon build`` (isolated install,
ROS_VERSION=2 as a sourced ROS 2 sets it) builds the interfaces and the nodes, the executables land in
``install/tutorial_controller/lib/tutorial_controller/`` where ``ros2 run`` looks (the ament index's package
prefix + lib/<package>), and with only the workspace's ``install/setup.sh`` sourced (colcon-bash, which writes setup.bash, has no
place in the venv) (no checkout on
PYTHONPATH) the installed server and ``tutorial_ros2`` drive the simulator: a goal succeeds."""
import os
import subprocess
import sys

import pytest

from conftest import ROOT

VENV = os.path.dirname(os.path.dirname(sys.executable))
EXECUTABLES = ('servo_sim', 'servo_server', 'servo_client', 'air2_sim', 'air2_odometry', 'air2_server', 'air2_client',
               'tutorial_launch', 'tutorial_ros2')


@pytest.fixture(scope='module')
def workspace(tmp_path_factory, logs):
    ws = tmp_path_factory.mktemp('ros2_ws')
    (ws / 'src').mkdir()
    os.symlink(os.path.realpath(ROOT), ws / 'src' / 'tutorial_controller')   # as a clone would be
    env = {k: v for k, v in os.environ.items() if k not in NOT_A_USERS}
    env.update(ROS_VERSION='2', AMENT_PREFIX_PATH=VENV, CMAKE_PREFIX_PATH=VENV,
               PATH=os.pathsep.join([os.path.join(VENV, 'bin'), '/usr/bin', '/bin']))
    log = os.path.join(logs, 'colcon_workspace_build.log')
    with open(log, 'w') as out:
        done = subprocess.run([os.path.join(VENV, 'bin', 'colcon'), 'build', '--event-handlers', 'console_direct-',
                               '--cmake-args', '-DBUILD_TESTING=OFF', '-DPython3_EXECUTABLE=' + sys.executable],
                              cwd=ws, env=env, stdout=out, stderr=subprocess.STDOUT, timeout=600)
    assert done.returncode == 0, open(log).read()[-3000:]
    return ws


# the environment this test runs in that a user's shell would not have: the checkout's paths, and the mark
# of the wheels' bootstrap (the venv's python sets LD_LIBRARY_PATH once per process tree, then marks it)
NOT_A_USERS = ('PYTHONPATH', 'AMENT_PREFIX_PATH', 'LD_LIBRARY_PATH', '_ROS_WHEELS_BOOTSTRAP_COMPLETE', 'VIRTUAL_ENV')


def sourced(ws, command):
    """``command`` (a shell line) with the workspace's install/setup.sh sourced, in an environment
    without the checkout (no PYTHONPATH, the ROS 2 venv on PATH)."""
    env = {k: v for k, v in os.environ.items() if k not in NOT_A_USERS}
    env.update(AMENT_PREFIX_PATH=VENV, PATH=os.pathsep.join([os.path.join(VENV, 'bin'), '/usr/bin', '/bin']))
    return ['bash', '-c', '. %s/install/setup.sh && %s' % (ws, command)], env


def test_colcon_build_installs_the_executables_where_ros2_run_finds_them(workspace):
    names = sorted(os.listdir(workspace / 'install'))
    assert {'tutorial_controller'} <= set(names), names
    command, env = sourced(workspace, 'python -c "from ament_index_python.packages import get_package_prefix as p; '
                                      'import tutorial_controller, tutorial_controller_interfaces; '
                                      'print(p(\'tutorial_controller\')); print(tutorial_controller.__file__); '
                                      'print(tutorial_controller_interfaces.__file__)"')
    prefix, package, interfaces = subprocess.run(command, env=env, capture_output=True, text=True,
                                                 check=True, timeout=60).stdout.split()
    assert prefix == str(workspace / 'install' / 'tutorial_controller')
    assert package.startswith(prefix + '/lib/') and interfaces.startswith(prefix + '/lib/')   # not the checkout
    for name in EXECUTABLES:
        assert os.access(os.path.join(prefix, 'lib', 'tutorial_controller', name), os.X_OK), name
    for name in ('config/ros2/tutorial.yaml', 'launch/tutorial.launch', 'urdf/servo.urdf', 'package.xml'):
        assert os.path.isfile(os.path.join(prefix, 'share', 'tutorial_controller', name)), name


def test_the_installed_server_runs_a_goal_against_the_simulator(workspace, nodes, logs):
    nodes('tutorial_controller.ros2.servo.sim_node', [('use_sim_time', 'true'), ('command_mode', 'velocity')])
    lib = workspace / 'install' / 'tutorial_controller' / 'lib' / 'tutorial_controller'
    share = workspace / 'install' / 'tutorial_controller' / 'share' / 'tutorial_controller'
    command, env = sourced(workspace, 'exec %s/servo_server pid --ros-args --params-file %s/config/ros2/tutorial.yaml '
                           '-p goal_tolerance:=0.05' % (lib, share))
    with open(os.path.join(logs, 'installed_servo_server.log'), 'w') as out:
        server = subprocess.Popen(command, env=env, stdout=out, stderr=subprocess.STDOUT)
    try:
        command, env = sourced(workspace, '%s/tutorial_ros2 action send_goal /pid_control '
                                          'tutorial_controller_interfaces/action/Tutorial "{position: 0.5}"' % lib)
        for _ in range(5):   # a goal the server takes before its first encoder reading aborts, and says so
            done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=120)
            if not done.stdout.rstrip().endswith('ABORTED'):
                break
            assert 'aborted: no reading of servo_joint on /sensor/encoder/servo yet' in open(out.name).read()
        assert done.returncode == 0 and done.stdout.rstrip().endswith('Goal finished with status: SUCCEEDED'), (
            done.stdout, done.stderr)
    finally:
        server.terminate()
        assert server.wait(10) == 0
