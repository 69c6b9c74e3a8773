#!/usr/bin/env bash
# Runs the whole suite: the unit tests (pytest, no master), the Python 3.8 check (tools/py38.sh), the ROS 2
# tests (pytest over test/ros2 under the ROS 2 venv: rclpy on Fast DDS, a ROS domain of their own) and every
# test/rostest/*.test with rostest (each starts its own master on a free port, so they run side by side),
# TEST_JOBS at a time (default 3: a rostest mostly waits on simulated time, so three keep two cores busy), one
# of them a ROS 2 job at most.
# Longest first (by its time-limit), so the last to finish are short. The scenarios of PLAIN run a second
# time with the nodes on the public rospy/actionlib API only (transport_tuning:=false; jobs 'name@plain').
# Ends with one line 'summary: N passed, N failed'.
# Options: --unit-only, --rostest-only, --ros2-only, or names of .test files to run only those
# ('name.test@plain': the plain run of one). TEST_JOBS=1: one by one.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${TEST_OUTPUT:-$root/output/test}
jobs=${TEST_JOBS:-3}
# the servo's and AIR-2's scenarios of goals, preemption, cancel, bad input, faults and restarts, run again
# with transport_tuning:=false: the behaviour holds on the public API alone
PLAIN=(pid_goal_switch pid_preempt pid_bad_goal pid_stamp_order pid_shutdown pid_time_jump pid_liveness
       pid_encoder_timeout pid_convergence fuzzy_preempt servo_sim_watchdog air2_control_preempt
       air2_control_bad_input air2_control_time_jump)
# the ROS 2 tests of the second ROS 2 job (ros2_more), beside the first (ros2): the longest ones
ROS2_MORE=(test_step_response.py test_goal_storm.py test_fuzzy_server.py test_air2_server.py)
# the ROS 2 jobs run on ROS2_DISTRO (default jazzy); the job ros2_other runs the short server test on the
# other distribution (a goal and its take-over, cancel, bad goals): the same code on both
source "$root/tools/ros2_distro.sh"
OTHER_DISTRO=$(for d in "${ROS2_DISTROS[@]}"; do [ "$d" != "$ROS2_DISTRO" ] && echo "$d"; done | head -1)
OTHER_TESTS='takes_over or cancel or bad_goal'
# the colcon workspace build (a second ROS 2 build: a job of its own, beside the others)
WORKSPACE=test_colcon_workspace.py
mkdir -p "$out"
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "TEST_JOBS must be a positive integer, not '$jobs'" >&2; exit 2; }
run_unit=1; run_ros=1; run_ros2=1; only=()
for a in "$@"; do
  case "$a" in
    --unit-only) run_ros=0; run_ros2=0 ;;
    --rostest-only) run_unit=0; run_ros2=0 ;;
    --ros2-only) run_unit=0; run_ros=0 ;;
    *) only+=("$a") ;;
  esac
done
[ ${#only[@]} -gt 0 ] && run_unit=0 && run_ros2=0

# One job (a subshell) writes '<passed> <failed> <seconds> <CPU seconds>' to $out/<name>.counts, the CPU
# being its processes' user + system time (rostest reaps its nodes, so theirs is included); its output
# goes to $out/<name>.log.
cpu_seconds() {   # $1: `times` output (this job's shell, then its children): their user + system s
  tail -n 1 "$1" | /usr/bin/python3 -c '
import re, sys
print("%.1f" % sum(float(m) * 60 + float(s) for m, s in re.findall(r"(\d+)m([\d.]+)s", sys.stdin.read())))'
}
pytest_job() {   # $1: unit (test/unit), install (test/install_space: a second catkin build), ros2 (test/ros2) or py38
  local name=$1 start=$(date +%s) dir=unit env=env.sh
  [ "$name" = install ] && dir=install_space
  local select=()
  local distro=$ROS2_DISTRO overrides=()
  if [ "$name" = ros2 ]; then
    dir=ros2 env=ros2_env.sh
    for f in "${ROS2_MORE[@]}" "$WORKSPACE"; do select+=(--ignore "$root/test/ros2/$f"); done
  fi
  [ "$name" = ros2_workspace ] && dir=ros2/$WORKSPACE && env=ros2_env.sh
  [ "$name" = ros2_other ] && dir=ros2/test_servo_server.py && env=ros2_env.sh && distro=$OTHER_DISTRO \
    && overrides=(ROS2_VENV= ROS2_WS=) && select=(-k "$OTHER_TESTS")
  if [ "$name" = ros2_more ]; then
    dir=ros2/${ROS2_MORE[0]} env=ros2_env.sh
    for f in "${ROS2_MORE[@]:1}"; do select+=("$root/test/ros2/$f"); done
  fi
  if [ "$name" = py38 ]; then   # its own venv of a Python 3.8 interpreter, made here if missing
    bash "$root/tools/py38.sh" --junitxml="$out/$name.xml" > "$out/$name.log" 2>&1
  else
    env ${overrides[@]+"${overrides[@]}"} ROS2_DISTRO="$distro" TEST_OUTPUT="$out" "$root/tools/$env" python -m pytest -q -p no:cacheprovider "$root/test/$dir" \
      ${select[@]+"${select[@]}"} --junitxml="$out/$name.xml" > "$out/$name.log" 2>&1
  fi
  local rc=$? p=0 f=1
  [ -f "$out/$name.xml" ] && read -r p f < <(/usr/bin/python3 "$root/tools/junit_counts.py" "$out/$name.xml")
  [ $rc -ne 0 ] && [ "$f" -eq 0 ] && f=1
  times > "$out/$name.times"   # the builtin, in this job's own shell (a $(...) would fork and count nothing)
  echo "$p $f $(( $(date +%s) - start )) $(cpu_seconds "$out/$name.times")" > "$out/$name.counts"
}

results_base() {   # $1: a job's name: where rostest writes its results (plain runs apart)
  case "$1" in *@plain) echo "$out/rostest-plain" ;; *) echo "$out/rostest" ;; esac
}
rostest_job() {   # $1: name, or name@plain (the same scenario with transport_tuning:=false)
  local job=$1 name=${1%@plain} start=$(date +%s) base extra=()
  base=$(results_base "$job")
  local results="$base/tutorial_controller"
  [ "$job" != "$name" ] && extra=(transport_tuning:=false)
  rm -f "$results/rostest-test_rostest_$name.xml"
  for tn in $(grep -o 'test-name="[^"]*"' "$root/test/rostest/$name.test" | cut -d'"' -f2); do
    rm -f "$results/rosunit-$tn.xml"
  done
  "$root/tools/env.sh" rostest --results-base-dir="$base" tutorial_controller "$name.test" ${extra[@]+"${extra[@]}"} \
    > "$out/$job.log" 2>&1
  local rc=$? p f
  read -r p f < <(/usr/bin/python3 "$root/tools/junit_counts.py" --rostest "$root/test/rostest/$name.test" "$results")
  [ $rc -ne 0 ] && [ "$f" -eq 0 ] && f=1
  times > "$out/$job.times"
  echo "$p $f $(( $(date +%s) - start )) $(cpu_seconds "$out/$job.times")" > "$out/$job.counts"
}

names=()
[ $run_unit -eq 1 ] && names+=(unit py38)
[ $run_ros2 -eq 1 ] && names+=(ros2 ros2_more ros2_workspace ros2_other)
if [ $run_ros -eq 1 ]; then
  if [ ${#only[@]} -gt 0 ]; then
    for t in "${only[@]}"; do t=$(basename "$t"); names+=("${t/.test/}"); done
  else
    # longest first: the time-limit each scenario declares
    mapfile -t -O ${#names[@]} names < <(cd "$root/test/rostest" && for t in *.test "${PLAIN[@]/%/.test@plain}"; do
      limit=$(grep -o 'time-limit="[0-9.]*"' "${t%@plain}" | head -1 | cut -d'"' -f2)
      job=${t/.test/}; echo "${limit:-60} $job"; done | sort -k1,1nr -k2,2 | cut -d' ' -f2)
  fi
fi
# the install-space build last: its burst of processes is the heaviest load beside the first, longest rostests
[ $run_unit -eq 1 ] && names+=(install)
for name in "${names[@]}"; do
  if [ "$name" != unit ] && [ "$name" != install ] && [ "$name" != py38 ] && [[ "$name" != ros2* ]] \
      && [ ! -f "$root/test/rostest/${name%@plain}.test" ]; then
    echo "no such rostest: test/rostest/$name.test" >&2; exit 2
  fi
done

declare -A running=()   # pid -> name
report() {   # one finished job: its line, and the tail of its log if it failed
  local name=$1 p=0 f=1 s='?' c='?'
  [ -f "$out/$name.counts" ] && read -r p f s c < "$out/$name.counts"
  local what="rostest $name"
  [[ "$name" == *@plain ]] && what="rostest ${name%@plain} (transport_tuning:=false)"
  [ "$name" = unit ] && what="unit tests (pytest, no master)"
  [ "$name" = install ] && what="install-space tests (pytest, no master)"
  [ "$name" = py38 ] && what="Python 3.8 check (pytest in .venv38: compile, APIs, pure unit tests)"
  [ "$name" = ros2 ] && what="ROS 2 tests on $ROS2_DISTRO (pytest, rclpy on Fast DDS)"
  [ "$name" = ros2_more ] && what="ROS 2 tests on $ROS2_DISTRO, the longest (${ROS2_MORE[*]})"
  [ "$name" = ros2_workspace ] && what="ROS 2 colcon workspace on $ROS2_DISTRO ($WORKSPACE)"
  [ "$name" = ros2_other ] && what="ROS 2 server test on $OTHER_DISTRO (test_servo_server.py -k '$OTHER_TESTS')"
  echo "=== $what: $p passed, $f failed in $s s, CPU $c s (log: $out/$name.log)"
  if [ "$f" -ne 0 ] || [ "$p" -eq 0 ]; then tail -n 40 "$out/$name.log"; fi
}
wait_one() {
  local pid
  wait -n -p pid "${!running[@]}"
  report "${running[$pid]}"
  unset "running[$pid]"
}
suite_start=$(date +%s)
echo "running ${#names[@]} jobs, $jobs at a time (TEST_JOBS)"
# One ROS 2 job at a time (each starts real-time nodes on a 1 kHz /clock; two of them beside a third job
# oversubscribe the two cores several times over): the next job is the first in order that may start.
ros2_running() {
  local n
  for n in "${running[@]}"; do [[ "$n" == ros2* ]] && return 0; done
  return 1
}
pending=("${names[@]}")
while [ ${#pending[@]} -gt 0 ]; do
  while [ ${#running[@]} -ge "$jobs" ]; do wait_one; done
  pick=-1
  for i in "${!pending[@]}"; do
    if [[ "${pending[$i]}" == ros2* ]] && ros2_running; then continue; fi
    pick=$i; break
  done
  if [ "$pick" -lt 0 ]; then wait_one; continue; fi
  name=${pending[$pick]}
  unset "pending[$pick]"
  pending=(${pending[@]+"${pending[@]}"})
  rm -f "$out/$name.counts"
  case "$name" in unit|install|py38|ros2*) pytest_job "$name" & ;; *) rostest_job "$name" & ;; esac
  running[$!]=$name
done
while [ ${#running[@]} -gt 0 ]; do wait_one; done

passed=0; failed=0; failures=()
for name in "${names[@]}"; do
  p=0; f=1
  [ -f "$out/$name.counts" ] && read -r p f _ < "$out/$name.counts"
  passed=$((passed + p)); failed=$((failed + f))
  if [ "$f" -ne 0 ] || [ "$p" -eq 0 ]; then failures+=("$name"); fi
done
why() {   # $1: a failed job's name: its failures' own texts (a CI log keeps only the suite's tail)
  case "$1" in
    unit|install|py38|ros2*) [ -f "$out/$1.xml" ] && /usr/bin/python3 "$root/tools/junit_counts.py" --why "$out/$1.xml" ;;
    *) /usr/bin/python3 "$root/tools/junit_counts.py" --why --rostest "$root/test/rostest/${1%@plain}.test" \
         "$(results_base "$1")/tutorial_controller" ;;
  esac 2>&1 | head -n 60 | sed 's/^/  /'
}
for name in ${failures[@]+"${failures[@]}"}; do echo "FAILED: $name"; why "$name"; done
echo "summary: $passed passed, $failed failed in $(( $(date +%s) - suite_start )) s"
[ ${#failures[@]} -eq 0 ] && [ $passed -gt 0 ]
