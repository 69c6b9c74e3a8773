"""Where the package's files are (urdf/, config/) and where demos and benches write (output/).

From a checkout (the quick start's workspace, or a workspace of yours with the checkout in its src/) the
files sit beside the sources, and the output goes to the checkout's output/. From an install space
(`catkin_make install`) the Python package lies under lib/python3/dist-packages, the files under
share/tutorial_controller, found through rospkg; the output then goes to ~/.ros/tutorial_controller/.
"""
import os

PACKAGE = 'tutorial_controller'
# the real path: the quick start's workspace reaches the checkout through links
_CHECKOUT = os.path.normpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', '..'))
_IN_CHECKOUT = os.path.isfile(os.path.join(_CHECKOUT, 'package.xml'))


def in_checkout():
    return _IN_CHECKOUT


def package_file(*parts):
    """A file of the package, e.g. ``package_file('urdf', 'servo.urdf')``."""
    if in_checkout():
        root = _CHECKOUT
    else:
        import rospkg
        root = rospkg.RosPack().get_path(PACKAGE)
    return os.path.join(root, *parts)


def output_dir(*parts):
    """Where a demo or bench writes, e.g. ``output_dir('demo')`` (not created here)."""
    if in_checkout():
        return os.path.join(_CHECKOUT, 'output', *parts)
    import rospkg
    return os.path.join(rospkg.get_ros_home(), PACKAGE, *parts)
