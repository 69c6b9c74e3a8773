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
