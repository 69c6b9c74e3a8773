#!/usr/bin/env bash
# Installs what is missing, idempotently: Debian's ROS 1 packages (tools/apt-packages.txt; with --viz also
# tools/apt-packages-viz.txt), a virtual environment .venv made from Debian's /usr/bin/python3 with
# --system-site-packages (requirements.txt), and the ROS 2 flavour's venv of each distribution,
# .venv-ros2-jazzy and .venv-ros2-kilted, made from the same interpreter without them
# (requirements-ros2-<distro>.txt; tools/ros2_distro.sh). ROS2_DISTRO=jazzy|kilted: only that one
# (ROS2_VENV then names its folder).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
venv=${VENV:-$root/.venv}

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

# The ROS 2 venvs: their own interpreter's packages only (ROS 1's Debian modules would clash with the wheels).
ros2_venv() {   # the venv of ROS2_DISTRO, made and brought up to its requirements file
  source "$root/tools/ros2_distro.sh"
  if [ ! -x "$venv2/bin/python" ] || [ "$("$venv2/bin/python" -c 'import sys; print(sys.base_prefix)' 2>/dev/null)" != /usr ]; then
    echo "setup: creating $venv2 from /usr/bin/python3 (no system site packages)"
    rm -rf "$venv2"
    /usr/bin/python3 -m venv "$venv2"
  fi
  local stamp2="$venv2/.requirements.sha256" want2
  want2=$(sha256sum "$ros2_requirements" | cut -d' ' -f1)
  if [ "$(cat "$stamp2" 2>/dev/null)" != "$want2" ]; then
    echo "setup: installing the ROS 2 $ROS2_DISTRO wheels into $venv2"
    "$venv2/bin/pip" install -q --disable-pip-version-check -r "$ros2_requirements"
    # The wheels' exported CMake targets name the include folders of the machine that built them
    # (/opt/python/cpXY-cpXY/...): point them at Debian's Python headers and this venv's numpy.
    local numpy_include pyver tag
    numpy_include=$("$venv2/bin/python" -c 'import numpy; print(numpy.get_include())')
    pyver=$("$venv2/bin/python" -c 'import sys; print("%d.%d" % sys.version_info[:2])')
    tag=cp${pyver/./}-cp${pyver/./}
    { grep -l "/opt/python/$tag/" "$venv2"/share/*/cmake/*.cmake || true; } | while read -r f; do
      sed -i -e "s#/opt/python/$tag/include/python$pyver#/usr/include/python$pyver#g" \
        -e "s#/opt/python/$tag/lib/python$pyver/site-packages/numpy/_core/include#$numpy_include#g" "$f"
    done
    echo "$want2" > "$stamp2"
  fi
}
if [ -n "${ROS2_DISTRO:-}" ]; then
  ros2_venv
else
  for distro in jazzy kilted; do (ROS2_DISTRO=$distro; unset ROS2_VENV; ros2_venv); done
fi
