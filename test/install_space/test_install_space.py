"""`catkin_make install` gives a working install space (no master needed; about 20 s: a second build).

From the install space the package must find its files under share/ (not beside sources that are not
there), its installed nodes must run the node interpreter (the venv), and the files its nodes open by
default must exist. Run in a clean environment with only the install space sourced."""
import os
import subprocess
import sys

import pytest

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), '..', '..'))
NODE_PYTHON = os.path.join(os.environ.get('VENV') or os.path.join(ROOT, '.venv'), 'bin', 'python3')   # as build.sh

PROBE = r'''
import os
from tutorial_controller import resources
from tutorial_controller.ros1.air2 import server, sim_node
from tutorial_controller.fuzzy import package_definition_path
from tutorial_controller.servo.plant import default_urdf_path
from tutorial_controller.air2.plant import default_urdf_path as air2_urdf
files = [default_urdf_path(), air2_urdf(), package_definition_path('servo'),
         resources.package_file('config', 'air2.yaml'), resources.package_file('config', 'air2_control.yaml')]
files += [p.default for p in server.SERVER_PARAMS if p.name.endswith('_definition')]
files += [resources.package_file('web', name) for name in ('servo.html', 'air2.html', 'vendor/uplot/uPlot.iife.min.js')]
print(resources.in_checkout())
for f in files:
    print(f, os.path.isfile(f))
print(resources.output_dir('demo'))
'''


@pytest.fixture(scope='module')
def install_space(tmp_path_factory):
    ws = tmp_path_factory.mktemp('ws')
    env = dict(os.environ, WS=str(ws), BUILD_TARGET='install')   # the build's own flags, one build
    result = subprocess.run(['bash', os.path.join(ROOT, 'tools', 'build.sh')], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    assert result.returncode == 0, result.stdout[-3000:]
    return ws / 'install'


def in_install_space(install, command):
    """``command`` in a shell with only the install space sourced (no devel space, no checkout paths)."""
    script = 'source %s/setup.bash && %s' % (install, command)
    env = {'PATH': '/usr/bin:/bin', 'HOME': os.environ.get('HOME', '/root')}
    return subprocess.run(['bash', '-c', script], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True, timeout=120)


def test_installed_nodes_run_the_node_interpreter(install_space):
    bin_dir = install_space / 'lib' / 'tutorial_controller'
    scripts = sorted(os.listdir(os.path.join(ROOT, 'scripts')))
    assert sorted(os.listdir(str(bin_dir))) == scripts
    for name in scripts:
        with open(str(bin_dir / name)) as f:
            assert f.readline().strip() == '#!' + NODE_PYTHON, name
        assert os.access(str(bin_dir / name), os.X_OK), name


def test_the_package_finds_its_files_in_share(install_space):
    result = in_install_space(install_space, '%s -c "%s"' % (NODE_PYTHON, PROBE.replace('"', '\\"')))
    assert result.returncode == 0, result.stderr
    lines = result.stdout.split('\n')
    assert lines[0] == 'False'   # not the checkout: the install space's own files
    share = str(install_space / 'share' / 'tutorial_controller')
    checked = [line.rsplit(' ', 1) for line in lines[1:] if line.endswith((' True', ' False'))]
    assert len(checked) == 10, result.stdout
    for path, exists in checked:
        assert path.startswith(share) and exists == 'True', path
    assert lines[len(checked) + 1].endswith('.ros/tutorial_controller/demo'), result.stdout


def test_an_installed_command_runs(install_space):
    # export_fll from the installed definition, cross-checked with the fuzzylite CLI (needs no master)
    result = in_install_space(install_space, 'rosrun tutorial_controller export_fll --verify -o /dev/null')
    assert result.returncode == 0, result.stdout + result.stderr


if __name__ == '__main__':
    sys.exit(pytest.main([__file__, '-v']))
