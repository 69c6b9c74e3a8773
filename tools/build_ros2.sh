#!/usr/bin/env bash
# Builds the package for ROS 2 with colcon from the ROS 2 venv, as a ROS 2 user builds it in a workspace
# (ROS_VERSION=2: package.xml's ament_cmake build type; cmake/ros2.cmake): the interface package
# tutorial_controller_interfaces (the repository's own action/*.action), the Python package and the nodes'
# executables (lib/tutorial_controller/), into .ws-ros2-<distro> (ROS2_WS): build/, install/ (one merged
# prefix), log/. Each distribution of tools/ros2_distro.sh, or ROS2_DISTRO's alone. Skipped when nothing it
# is made from has changed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)

build_one() {
  source "$root/tools/ros2_distro.sh"
  [ -x "$venv2/bin/colcon" ] || { echo "build: no colcon in $venv2: run 'make setup' first" >&2; exit 1; }
  local inputs stamp start
  inputs=$( (cd "$root" && sha256sum action/*.action interfaces/tutorial_controller_interfaces/* package.xml \
    CMakeLists.txt cmake/ros2*; find src config launch urdf -type f ! -name "*.pyc" | sort | xargs sha256sum; \
    cat "$venv2/.requirements.sha256"; echo "$venv2") | sha256sum | cut -d' ' -f1)
  stamp="$ws2/install/.inputs.sha256"
  if [ "$(cat "$stamp" 2>/dev/null)" = "$inputs" ]; then
    echo "build: ROS 2 $ROS2_DISTRO package up to date in $ws2"
    return 0
  fi
  # the workspace's src/ holds a link to this checkout, as a user's holds a clone (and the venv, inside the
  # checkout, is then outside the package's source folder, where CMake refuses an exported include path)
  mkdir -p "$ws2/src"
  ln -sfn "$root" "$ws2/src/tutorial_controller"
  start=$(date +%s)
  # Only the venv and Debian's tools on PATH (a pyenv python3 may come first); CMake finds the wheels'
  # packages through the venv prefix, and rosidl's generators run under the venv's interpreter.
  env -u PYTHONPATH -u ROS_DISTRO ROS_VERSION=2 PATH="$venv2/bin:/usr/bin:/bin" AMENT_PREFIX_PATH="$venv2" \
    CMAKE_PREFIX_PATH="$venv2" "$venv2/bin/colcon" --log-base "$ws2/log" build --merge-install \
    --base-paths "$ws2/src" --build-base "$ws2/build" --install-base "$ws2/install" --event-handlers console_direct- \
    --cmake-args -DPython3_EXECUTABLE="$venv2/bin/python3" -DBUILD_TESTING=OFF -DCMAKE_BUILD_TYPE=Release \
    > "$ws2/build.log" 2>&1 || { tail -n 60 "$ws2/build.log"; echo "build: colcon failed (log: $ws2/build.log)"; exit 1; }
  echo "$inputs" > "$stamp"
  echo "build: ROS 2 $ROS2_DISTRO package built with colcon in $(( $(date +%s) - start )) s into $ws2/install"
}

if [ -n "${ROS2_DISTRO:-}" ]; then
  build_one
else
  for distro in jazzy kilted; do (ROS2_DISTRO=$distro; unset ROS2_VENV ROS2_WS; build_one); done
fi
