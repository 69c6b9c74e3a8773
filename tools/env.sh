#!/usr/bin/env bash
# Runs a command in the package's environment: the built workspace sourced and the venv first on PATH,
# so that nodes started by rosrun/roslaunch/rostest run under the venv's interpreter.
#   tools/env.sh roslaunch tutorial_controller tutorial.launch
root=$(cd "$(dirname "$0")/.." && pwd)
ws=${WS:-$root/.ws}
venv=${VENV:-$root/.venv}
[ -f "$ws/devel/setup.bash" ] || { echo "env: no workspace at $ws: run 'make build' first" >&2; exit 1; }
# shellcheck disable=SC1091
source "$ws/devel/setup.bash"
export PATH="$venv/bin:$PATH"
export VIRTUAL_ENV="$venv"
export PYTHONDONTWRITEBYTECODE=1
export MPLBACKEND=Agg
exec "$@"
