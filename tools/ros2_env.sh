#!/usr/bin/env bash
# Runs a command in the ROS 2 flavour's environment (ROS2_DISTRO: jazzy, the default, or kilted;
# tools/ros2_distro.sh): the distribution's venv first on PATH (its python sets up the wheels' library path
# as it starts), the package as tools/build_ros2.sh installed it into the workspace (interfaces, Python
# package; its executables, lib/tutorial_controller/, on PATH), this checkout's sources ahead of the
# installed copy, discovery on this machine only unless ROS_AUTOMATIC_DISCOVERY_RANGE says otherwise.
#   tools/ros2_env.sh servo_sim --ros-args -p use_sim_time:=true
#   tools/ros2_env.sh python -m tutorial_controller.ros2.servo.sim_node --ros-args -p use_sim_time:=true
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/tools/ros2_distro.sh"
prefix=$ws2/install
[ -d "$prefix/share/tutorial_controller_interfaces" ] || {
  echo "ros2_env: no ROS 2 $ROS2_DISTRO build at $prefix: run 'make build' first" >&2; exit 1; }
site=$("$venv2/bin/python" -c 'import sys; print("python%d.%d" % sys.version_info[:2])')/site-packages
export ROS2_DISTRO ROS_VERSION=2
export AMENT_PREFIX_PATH="$prefix:$venv2"
export LD_LIBRARY_PATH="$prefix/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export PYTHONPATH="$root/src:$prefix/lib/$site"
export PATH="$prefix/lib/tutorial_controller:$venv2/bin:$PATH"
export VIRTUAL_ENV="$venv2"
export ROS_AUTOMATIC_DISCOVERY_RANGE=${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}
export PYTHONDONTWRITEBYTECODE=1
exec "$@"
