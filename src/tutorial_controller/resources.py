"""Where the package's files are (urdf/, config/) and where demos and benches write (output/).

From a checkout (the quick start's workspace, or a workspace of yours with the checkout in its src/) the
files sit beside the sources, and the output goes to the checkout's output/. From an install space
(`catkin_make install` on ROS 1, `colcon build` on ROS 2) the Python package lies under
lib/python3*/{dist,site}-packages, the files under share/tutorial_controller of the same prefix (found from
this file's place, so that no rospkg or ament index library is needed); the output then goes to
$ROS_HOME/tutorial_controller/ (~/.ros by default).
"""
import os

PACKAGE = 'tutorial_controller'
# the real path: the quick start's workspace reaches the checkout through links
_HERE = os.path.dirname(os.path.realpath(__file__))
_CHECKOUT = os.path.normpath(os.path.join(_HERE, '..', '..'))
_IN_CHECKOUT = os.path.isfile(os.path.join(_CHECKOUT, 'package.xml'))
# an install space: <prefix>/lib/<python>/<site>/tutorial_controller/ -> <prefix>/share/tutorial_controller
_INSTALLED_SHARE = os.path.normpath(os.path.join(_HERE, '..', '..', '..', '..', 'share', PACKAGE))


def in_checkout():
    return _IN_CHECKOUT


def package_file(*parts):
    """A file of the package, e.g. ``package_file('urdf', 'servo.urdf')``."""
    if in_checkout():
        root = _CHECKOUT
    elif os.path.isfile(os.path.join(_INSTALLED_SHARE, 'package.xml')):
        root = _INSTALLED_SHARE
    else:
        import rospkg
        root = rospkg.RosPack().get_path(PACKAGE)
    return os.path.join(root, *parts)


def output_dir(*parts):
    """Where a demo or bench writes, e.g. ``output_dir('demo')`` (not created here)."""
    if in_checkout():
        return os.path.join(_CHECKOUT, 'output', *parts)
    ros_home = os.environ.get('ROS_HOME') or os.path.join(os.path.expanduser('~'), '.ros')
    return os.path.join(ros_home, PACKAGE, *parts)
