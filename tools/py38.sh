#!/usr/bin/env bash
# The Python 3.8 check (Noetic's Python; `make py38`, and a job of tools/run_tests.sh): makes .venv38 from a
# Python 3.8 interpreter (PY38, else pyenv's newest 3.8, else python3.8 on PATH) with the PyPI packages of
# tools/py38-requirements.txt, then runs with it test/py38 (every module compiles, no stdlib API newer than
# 3.8) and the unit tests that need no ROS (test/unit less tools/py38-deselect.txt). Arguments go to pytest.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
venv=${VENV38:-$root/.venv38}
requirements=$root/tools/py38-requirements.txt

is_38() { [ -x "$1" ] && "$1" -c 'import sys; sys.exit(sys.version_info[:2] != (3, 8))' 2>/dev/null; }
find_38() {
  local candidates=() pyenv_root
  [ -n "${PY38:-}" ] && candidates+=("$PY38")
  pyenv_root=$(pyenv root 2>/dev/null || echo "${PYENV_ROOT:-$HOME/.pyenv}")
  mapfile -t -O ${#candidates[@]} candidates < <(ls -d "$pyenv_root"/versions/3.8*/bin/python3 2>/dev/null | sort -rV)
  candidates+=("$(command -v python3.8 || true)")
  for p in "${candidates[@]}"; do is_38 "$p" && { echo "$p"; return 0; }; done
  return 1
}

since() { /usr/bin/python3 -c "import time; print('%.1f' % (time.time() - $1))"; }
stamp="$venv/.requirements.sha256"
want=$(sha256sum "$requirements" | cut -d' ' -f1)
if ! is_38 "$venv/bin/python" || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  python=$(find_38) || { echo "py38: no Python 3.8 interpreter (looked at PY38, pyenv's versions/3.8*, python3.8 on PATH)" >&2; exit 2; }
  start=$(date +%s.%N)
  if ! is_38 "$venv/bin/python"; then
    rm -rf "$venv"
    "$python" -m venv --without-pip "$venv"   # the interpreter's own pip installs into it (ensurepip costs more)
  fi
  if "$python" -m pip --python "$venv/bin/python" --version > /dev/null 2>&1; then   # pip >= 22.3
    "$python" -m pip --python "$venv/bin/python" install -q --disable-pip-version-check -r "$requirements"
  else
    "$venv/bin/python" -m pip --version > /dev/null 2>&1 || "$venv/bin/python" -m ensurepip -q
    "$venv/bin/python" -m pip install -q --disable-pip-version-check -r "$requirements"
  fi
  echo "$want" > "$stamp"
  echo "py38: $venv from $python with tools/py38-requirements.txt in $(since "$start") s"
fi

left_out=()
while read -r entry; do
  case "$entry" in
    *::*) left_out+=(--deselect "test/unit/$entry") ;;
    ?*) left_out+=(--ignore "test/unit/$entry") ;;
  esac
done < <(sed -e 's/#.*//' -e 's/[[:space:]]*$//' -e 's/^[[:space:]]*//' "$root/tools/py38-deselect.txt")

cd "$root"
export PYTHONPATH=$root/src PYTHONDONTWRITEBYTECODE=1 MPLBACKEND=Agg
exec "$venv/bin/python" -m pytest -q -p no:cacheprovider --rootdir="$root" test/py38 test/unit "${left_out[@]}" "$@"
