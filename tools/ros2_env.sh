#!/usr/bin/env bash
# Runs a command in the ROS 2 flavour's environment: the ROS 2 venv first on PATH (its python sets up the
# wheels' library path as it starts), the interfaces built by tools/build_ros2.sh, this checkout's sources,
# discovery on this machine only unless ROS_AUTOMATIC_DISCOVERY_RANGE says otherwise.
#   tools/ros2_env.sh python -m tutorial_controller.ros2.servo.sim_node --ros-args -p use_sim_time:=true
root=$(cd "$(dirname "$0")/.." && pwd)
venv2=${ROS2_VENV:-$root/.venv-ros2}
prefix=${ROS2_WS:-$root/.ws-ros2}/install
[ -d "$prefix/share/tutorial_controller_interfaces" ] || {
  echo "ros2_env: no ROS 2 interfaces at $prefix: run 'make build' first" >&2; exit 1; }
export AMENT_PREFIX_PATH="$prefix:$venv2"
export LD_LIBRARY_PATH="$prefix/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export PYTHONPATH="$root/src:$prefix/lib/python3.11/site-packages"
export PATH="$venv2/bin:$PATH"
export VIRTUAL_ENV="$venv2"
export ROS_AUTOMATIC_DISCOVERY_RANGE=${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}
export PYTHONDONTWRITEBYTECODE=1
exec "$@"
