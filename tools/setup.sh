#!/usr/bin/env bash
# Installs what is missing, idempotently: Debian's ROS 1 packages (tools/apt-packages.txt; with --viz also
# tools/apt-packages-viz.txt), a virtual environment .venv made from Debian's /usr/bin/python3 with
# --system-site-packages (requirements.txt), and the ROS 2 flavour's .venv-ros2 (ROS2_VENV) made from the
# same interpreter without them (requirements-ros2.txt).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
venv=${VENV:-$root/.venv}
venv2=${ROS2_VENV:-$root/.venv-ros2}

# --viz: also the optional viewers (tools/apt-packages-viz.txt: RViz)
lists=("$root/tools/apt-packages.txt")
[ "${1:-}" = "--viz" ] && lists+=("$root/tools/apt-packages-viz.txt")
mapfile -t apt_pkgs < <(cat "${lists[@]}" | grep -Ev '^\s*(#|$)')
missing=()
for p in "${apt_pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo=sudo
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq "${missing[@]}"
fi

# The venv must come from Debian's interpreter (a pyenv python3 may be first on PATH).
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c 'import rospy' 2>/dev/null; then
  echo "setup: creating $venv from /usr/bin/python3"
  rm -rf "$venv"
  /usr/bin/python3 -m venv --system-site-packages "$venv"
fi
stamp="$venv/.requirements.sha256"
want=$(sha256sum "$root/requirements.txt" | cut -d' ' -f1)
if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  echo "setup: installing PyPI packages into $venv"
  "$venv/bin/pip" install -q --disable-pip-version-check -r "$root/requirements.txt"
  echo "$want" > "$stamp"
fi

# The ROS 2 venv: its own interpreter's packages only (ROS 1's Debian modules would clash with the wheels).
if [ ! -x "$venv2/bin/python" ] || [ "$("$venv2/bin/python" -c 'import sys; print(sys.base_prefix)' 2>/dev/null)" != /usr ]; then
  echo "setup: creating $venv2 from /usr/bin/python3 (no system site packages)"
  rm -rf "$venv2"
  /usr/bin/python3 -m venv "$venv2"
fi
stamp2="$venv2/.requirements.sha256"
want2=$(sha256sum "$root/requirements-ros2.txt" | cut -d' ' -f1)
if [ "$(cat "$stamp2" 2>/dev/null)" != "$want2" ]; then
  echo "setup: installing the ROS 2 wheels into $venv2"
  "$venv2/bin/pip" install -q --disable-pip-version-check -r "$root/requirements-ros2.txt"
  # The wheels' exported CMake targets name the include folders of the machine that built them: point
  # them at Debian's Python headers and this venv's numpy, for the interface build.
  numpy_include=$("$venv2/bin/python" -c 'import numpy; print(numpy.get_include())')
  { grep -l '/opt/python/cp311-cp311/' "$venv2"/share/*/cmake/*.cmake || true; } | while read -r f; do
    sed -i -e "s#/opt/python/cp311-cp311/include/python3.11#/usr/include/python3.11#g" \
      -e "s#/opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include#$numpy_include#g" "$f"
  done
  echo "$want2" > "$stamp2"
fi
