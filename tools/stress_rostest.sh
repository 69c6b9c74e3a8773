#!/usr/bin/env bash
# Flake hunting: runs COPIES copies of one rostest side by side (each its own master), ROUNDS times, and
# prints each failure's own text. Under tools/load.sh it starves the test's own process as a busy CI does:
#   bash tools/load.sh bash tools/stress_rostest.sh pid_encoder_timeout 4 5
# Exit status 1 if any copy failed. Results and logs: output/stress/<round>.<copy>/.
set -uo pipefail
[ $# -ge 1 ] || { echo "usage: $0 NAME [COPIES (4)] [ROUNDS (3)]" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
name=$(basename "$1" .test); copies=${2:-4}; rounds=${3:-3}
[ -f "$root/test/rostest/$name.test" ] || { echo "no such rostest: test/rostest/$name.test" >&2; exit 2; }
out=$root/output/stress
rm -rf "$out"; mkdir -p "$out"
failed=0
for r in $(seq "$rounds"); do
  for c in $(seq "$copies"); do
    "$root/tools/env.sh" rostest --results-base-dir="$out/$r.$c" tutorial_controller "$name.test" \
      > "$out/$r.$c.log" 2>&1 &
  done
  wait
  for c in $(seq "$copies"); do
    results=$out/$r.$c/tutorial_controller
    read -r p f < <(/usr/bin/python3 "$root/tools/junit_counts.py" --rostest "$root/test/rostest/$name.test" "$results")
    if [ "$f" -ne 0 ] || [ "$p" -eq 0 ]; then
      failed=$((failed + 1))
      echo "round $r copy $c FAILED (log: $out/$r.$c.log)"
      /usr/bin/python3 "$root/tools/junit_counts.py" --why --rostest "$root/test/rostest/$name.test" "$results" | sed 's/^/  /'
    fi
  done
done
echo "stress $name: $failed of $((copies * rounds)) runs failed ($copies side by side, $rounds rounds)"
[ $failed -eq 0 ]
