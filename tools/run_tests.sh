#!/usr/bin/env bash
# Runs the whole suite: the unit tests (pytest, no master), then every test/rostest/*.test with rostest
# (each starts its own master). Ends with one line 'summary: N passed, N failed'.
# Options: --unit-only, --rostest-only, or names of .test files to run only those.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${TEST_OUTPUT:-$root/output/test}
mkdir -p "$out"
run_unit=1; run_ros=1; only=()
for a in "$@"; do
  case "$a" in
    --unit-only) run_ros=0 ;;
    --rostest-only) run_unit=0 ;;
    *) only+=("$a") ;;
  esac
done
passed=0; failed=0; failures=()

if [ $run_unit -eq 1 ] && [ ${#only[@]} -eq 0 ]; then
  echo "=== unit and install-space tests (pytest, no master)"
  "$root/tools/env.sh" python -m pytest -q -p no:cacheprovider "$root/test/unit" "$root/test/install_space" --junitxml="$out/unit.xml" 2>&1 \
    | tee "$out/unit.log"
  read -r p f < <(/usr/bin/python3 "$root/tools/junit_counts.py" "$out/unit.xml")
  passed=$((passed + p)); failed=$((failed + f))
  [ "$f" -eq 0 ] && [ "$p" -gt 0 ] || failures+=("unit tests")
fi

if [ $run_ros -eq 1 ]; then
  if [ ${#only[@]} -gt 0 ]; then tests=("${only[@]}"); else
    mapfile -t tests < <(cd "$root/test/rostest" && ls -1 *.test 2>/dev/null); fi
  for t in "${tests[@]}"; do
    name=$(basename "$t" .test)
    echo "=== rostest $name"
    start=$(date +%s)
    results="$out/rostest/tutorial_controller"
    rm -f "$results/rostest-test_rostest_$name.xml"
    for tn in $(grep -o 'test-name="[^"]*"' "$root/test/rostest/$name.test" | cut -d'"' -f2); do
      rm -f "$results/rosunit-$tn.xml"
    done
    "$root/tools/env.sh" rostest --results-base-dir="$out/rostest" tutorial_controller "$name.test" \
      > "$out/$name.log" 2>&1
    rc=$?
    read -r p f < <(/usr/bin/python3 "$root/tools/junit_counts.py" --rostest "$root/test/rostest/$name.test" "$results")
    [ $rc -ne 0 ] && [ "$f" -eq 0 ] && f=1
    passed=$((passed + p)); failed=$((failed + f))
    echo "    $p passed, $f failed in $(( $(date +%s) - start )) s (log: $out/$name.log)"
    if [ "$f" -ne 0 ] || [ "$p" -eq 0 ]; then
      failures+=("rostest $name"); tail -n 40 "$out/$name.log"
    fi
  done
fi

[ ${#failures[@]} -gt 0 ] && printf 'FAILED: %s\n' "${failures[@]}"
echo "summary: $passed passed, $failed failed"
[ ${#failures[@]} -eq 0 ] && [ $passed -gt 0 ]
