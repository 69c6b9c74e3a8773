#!/usr/bin/env bash
# Runs a command with every core kept busy: one busy-looping process per core (LOAD_PROCS overrides; 2 on
# the project's 2-core machines), at normal priority, for the whole run, killed after (by their own PIDs).
# The command's exit status is returned. A flake check: `bash tools/load.sh make test` three times.
#   usage: bash tools/load.sh COMMAND [ARG...]
set -uo pipefail
[ $# -gt 0 ] || { echo "usage: $0 COMMAND [ARG...]" >&2; exit 2; }
procs=${LOAD_PROCS:-$(nproc)}
busy=()
stop_load() {
  [ ${#busy[@]} -gt 0 ] && kill "${busy[@]}" 2>/dev/null
  wait "${busy[@]}" 2>/dev/null
  busy=()
}
trap stop_load EXIT
trap 'exit 130' INT TERM
for _ in $(seq "$procs"); do
  ( trap 'exit 0' TERM; while :; do :; done ) &
  busy+=($!)
done
echo "load: $procs busy processes (${busy[*]}) while running: $*" >&2
start=$(date +%s)
"$@"
rc=$?
echo "load: '$*' exited $rc after $(( $(date +%s) - start )) s under load" >&2
exit $rc
