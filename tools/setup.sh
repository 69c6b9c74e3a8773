#!/usr/bin/env bash
# Installs what is missing, idempotently: Debian's ROS 1 packages (tools/apt-packages.txt; with --viz also
# tools/apt-packages-viz.txt) and a virtual environment .venv made from Debian's /usr/bin/python3 with
# --system-site-packages (requirements.txt).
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
