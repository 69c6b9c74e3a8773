#!/usr/bin/env bash
# Builds the catkin workspace .ws (`make build` then builds the ROS 2 interfaces: tools/build_ros2.sh).
# Its src/tutorial_controller is a folder of links to this checkout's entries (not one link to the
# checkout, which would put .ws inside itself and loop rosrun's search).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
ws=${WS:-$root/.ws}
venv=${VENV:-$root/.venv}
pkg="$ws/src/tutorial_controller"
mkdir -p "$pkg"
find "$pkg" -maxdepth 1 -type l ! -exec test -e {} \; -delete   # links to entries that are gone
for entry in "$root"/* "$root"/.ci; do
  name=$(basename "$entry")
  case "$name" in .ws|.venv|.ws-ros2*|.venv-ros2*|output) continue ;; esac
  [ -e "$entry" ] && ln -sfn "$entry" "$pkg/$name"
done
cd "$ws"
# catkin runs under Debian's interpreter, never a pyenv one that may be first on PATH; the nodes get the venv's.
# BUILD_TARGET (e.g. install) is passed on to catkin_make.
PATH=/usr/bin:/bin:$PATH catkin_make ${BUILD_TARGET:+"$BUILD_TARGET"} -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DNODE_PYTHON_EXECUTABLE="$venv/bin/python3" -DCMAKE_BUILD_TYPE=Release \
  > "$ws/build.log" 2>&1 || { tail -n 60 "$ws/build.log"; echo "build: catkin_make failed (log: $ws/build.log)"; exit 1; }
echo "build: workspace ready at $ws"
