#!/usr/bin/env bash
# Builds the ROS 2 interface package (interfaces/tutorial_controller_interfaces: the repository's own action/*.action
# generated for ROS 2) with colcon from the ROS 2 venv, as a ROS 2 user builds a package, into .ws-ros2
# (ROS2_WS): build/, install/ (one merged prefix), log/. Skipped when nothing it is made from has changed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
venv2=${ROS2_VENV:-$root/.venv-ros2}
ws2=${ROS2_WS:-$root/.ws-ros2}
pkg="$root/interfaces/tutorial_controller_interfaces"
[ -x "$venv2/bin/colcon" ] || { echo "build: no colcon in $venv2: run 'make setup' first" >&2; exit 1; }
inputs=$( (cd "$root" && sha256sum action/*.action interfaces/tutorial_controller_interfaces/*; \
  cat "$venv2/.requirements.sha256"; echo "$venv2") | sha256sum | cut -d' ' -f1)
stamp="$ws2/install/.inputs.sha256"
if [ "$(cat "$stamp" 2>/dev/null)" = "$inputs" ]; then
  echo "build: ROS 2 interfaces up to date in $ws2"
  exit 0
fi
mkdir -p "$ws2"
start=$(date +%s)
# Only the venv and Debian's tools on PATH (a pyenv python3 may come first); CMake finds the wheels'
# packages through the venv prefix, and rosidl's generators run under the venv's interpreter.
env -u PYTHONPATH -u ROS_DISTRO PATH="$venv2/bin:/usr/bin:/bin" AMENT_PREFIX_PATH="$venv2" CMAKE_PREFIX_PATH="$venv2" \
  "$venv2/bin/colcon" --log-base "$ws2/log" build --merge-install --base-paths "$pkg" \
  --build-base "$ws2/build" --install-base "$ws2/install" --event-handlers console_direct- \
  --cmake-args -DPython3_EXECUTABLE="$venv2/bin/python3" -DBUILD_TESTING=OFF -DCMAKE_BUILD_TYPE=Release \
  > "$ws2/build.log" 2>&1 || { tail -n 60 "$ws2/build.log"; echo "build: colcon failed (log: $ws2/build.log)"; exit 1; }
echo "$inputs" > "$stamp"
echo "build: ROS 2 interfaces built with colcon in $(( $(date +%s) - start )) s into $ws2/install"
