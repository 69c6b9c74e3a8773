# Used by catkin_python_setup(); do not call directly.
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=['tutorial_controller', 'tutorial_controller.fuzzy', 'tutorial_controller.servo',
              'tutorial_controller.air2', 'tutorial_controller.ros', 'tutorial_controller.lab',
              'tutorial_controller.dashboard', 'tutorial_controller.control', 'tutorial_controller.sim',
              'tutorial_controller.process', 'tutorial_controller.ros2'],
    package_dir={'': 'src'},
))
