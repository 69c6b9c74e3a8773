#!/usr/bin/env bash
# The multi-machine check, as root: two network namespaces stand for two machines, "robot"
# (master + servo_sim + a robot-local recorder) and "off-board" (TutorialServer + TutorialClient + the
# driver), each with one end of a veth pair; the other ends meet in a third namespace where a user-space
# relay (tools/multimachine_relay.py: delay, loss, cuts without netem) passes the frames across.
# Addresses 10.213.7.1 (robot) and 10.213.7.2 (off-board) exist only inside these namespaces. The driver
# (tools/multimachine_check.py) runs a 1 rad step, goal switches, a step with 20 ms delay and 1 % loss each
# way, a 5 s cut mid-goal and a new goal after it; the report (stdout, and output/multimachine/report.txt)
# judges the cut on the robot's own record. Everything it starts runs in its namespaces, which it removes
# on exit (trap). Then the same for ROS 2 (tools/multimachine_ros2.py): servo_sim in "robot",
# TutorialServer and a driver in "off-board"; a goal, a cut mid-goal (the simulator's watchdog stops the
# servo, the server's liveness ends the goal), a goal after it. Bounded: 3-5 min, at most MM_TIMEOUT s (default 400) for the phases. Real time
# (real_time_factor 1). MM_CUT_S sets the cut's length (default 5 s), MM_COMMAND_TIMEOUT the simulator's.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
[ "$(id -u)" -eq 0 ] || { echo "multimachine: needs root (ip netns)" >&2; exit 2; }
[ -f "$root/.ws/devel/setup.bash" ] || { echo "multimachine: run 'make build' first" >&2; exit 2; }
out=${MM_OUTPUT:-$root/output/multimachine}
limit=${MM_TIMEOUT:-400}
command_timeout=${MM_COMMAND_TIMEOUT:-0.2}
id=$$
R=tcmm$id-robot; O=tcmm$id-off; L=tcmm$id-link
RA=10.213.7.1; OA=10.213.7.2
master=http://$RA:11311
rm -rf "$out"; mkdir -p "$out/logs"
relay_sock="$out/relay.sock"

cleanup() {
  for ns in $O $R $L; do
    pids=$(ip netns pids "$ns" 2>/dev/null)
    [ -n "$pids" ] && kill -INT $pids 2>/dev/null
  done
  [ -d "$out/logs" ] && echo "multimachine: logs in $out/logs" >&2
  sleep 2
  for ns in $O $R $L; do
    pids=$(ip netns pids "$ns" 2>/dev/null)
    [ -n "$pids" ] && { echo "multimachine: still running in $ns 2 s after SIGINT:" >&2
                        ps -o pid=,args= -p "$(echo $pids | tr ' ' ',')" | cut -c1-150 >&2; }
  done
  for _ in 1 2 3 4 5 6 7 8 9 10; do   # roslaunch and roscore take longer than the nodes
    [ -z "$(for ns in $O $R $L; do ip netns pids "$ns" 2>/dev/null; done)" ] && break
    sleep 0.5
  done
  for ns in $O $R $L; do
    pids=$(ip netns pids "$ns" 2>/dev/null)
    if [ -n "$pids" ]; then
      echo "multimachine: SIGKILL to what still runs in $ns 7 s after SIGINT: $pids" >&2
      kill -KILL $pids 2>/dev/null
    fi
    ip netns del "$ns" 2>/dev/null
  done
  rm -f "$relay_sock"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

for ns in $R $O $L; do ip netns add "$ns" && ip -n "$ns" link set lo up || exit 1; done
ip link add "mm${id}r0" type veth peer name "mm${id}rl" && ip link add "mm${id}o0" type veth peer name "mm${id}ol" || exit 1
ip link set "mm${id}r0" netns $R; ip link set "mm${id}rl" netns $L
ip link set "mm${id}o0" netns $O; ip link set "mm${id}ol" netns $L
ip -n $R addr add $RA/24 dev "mm${id}r0"; ip -n $O addr add $OA/24 dev "mm${id}o0"
for pair in "$R mm${id}r0" "$O mm${id}o0" "$L mm${id}rl" "$L mm${id}ol"; do
  set -- $pair
  ip -n "$1" link set "$2" up
  ip netns exec "$1" /usr/bin/python3 "$root/tools/multimachine_relay.py" offload-off "$2"
done
ip netns exec $L /usr/bin/python3 "$root/tools/multimachine_relay.py" relay "mm${id}rl" "mm${id}ol" "$relay_sock" \
  2> "$out/logs/relay.log" &

# ROS in a namespace: its own address, the robot's master, logs under $out
in_ns() { local ns=$1 ip=$2; shift 2
  ip netns exec "$ns" env -u ROS_HOSTNAME ROS_MASTER_URI=$master ROS_IP=$ip ROS_LOG_DIR="$out/logs" \
    ROS_HOME="$out/ros_home" "$root/tools/env.sh" "$@"; }
wait_for() { local what=$1 seconds=$2; shift 2
  for _ in $(seq 1 $((seconds * 2))); do "$@" > /dev/null 2>&1 && return 0; sleep 0.5; done
  echo "multimachine: no $what after $seconds s" >&2; return 1; }

ros1_pids=()
in_ns $R $RA roscore -p 11311 > "$out/logs/roscore.out" 2>&1 &
ros1_pids+=($!)
wait_for "master" 60 in_ns $O $OA rosparam get /run_id || exit 1
in_ns $R $RA roslaunch tutorial_controller servo_sim.launch command_timeout:=$command_timeout output:=screen \
  > "$out/logs/servo_sim.out" 2>&1 &
ros1_pids+=($!)
wait_for "/use_sim_time" 60 in_ns $O $OA rosparam get /use_sim_time || exit 1
in_ns $R $RA python "$root/tools/multimachine_check.py" record "$out/robot.csv" > "$out/logs/recorder.out" 2>&1 &
ros1_pids+=($!)
in_ns $O $OA rosrun tutorial_controller TutorialServer _command_mode:=velocity > "$out/logs/server.out" 2>&1 &
ros1_pids+=($!)
in_ns $O $OA rosrun tutorial_controller TutorialClient > "$out/logs/client.out" 2>&1 &
ros1_pids+=($!)

echo "multimachine: robot $RA (master, servo_sim), off-board $OA (TutorialServer, TutorialClient); running the phases"
in_ns $O $OA env MM_CUT_S="${MM_CUT_S:-5}" timeout "$limit" python "$root/tools/multimachine_check.py" drive "$relay_sock" "$out/drive.json" \
  > "$out/logs/driver.out" 2>&1
drive_rc=$?
[ $drive_rc -eq 0 ] || { echo "multimachine: the driver failed ($drive_rc), see $out/logs/driver.out" >&2; tail -n 20 "$out/logs/driver.out" >&2; }
{ "$root/tools/env.sh" python "$root/tools/multimachine_check.py" report "$out/robot.csv" "$out/drive.json" "$command_timeout"
  rc=$?
  echo "TutorialServer's goal log from the cut on:"
  awk '/preempted by a new goal 1\.0000/ {buf = ""} {buf = buf "  " $0 "\n"} END {printf "%s", buf}' \
    "$out/logs/server.out" | tail -n 8
  exit $rc; } | tee "$out/report.txt"
rc=${PIPESTATUS[0]}

# ROS 2: the same servo across the same link, after the ROS 1 nodes have ended: servo_sim in the robot's
# namespace, TutorialServer and the driver (tools/multimachine_ros2.py) in the off-board one. Discovery:
# Fast DDS's default multicast on the subnet (the relay passes every frame) and both addresses as static
# peers (ROS_STATIC_PEERS: unicast discovery that needs no multicast); a cut shorter than the participants'
# lease (Fast DDS's 20 s) keeps every match, so the link back needs no new discovery.
kill -INT "${ros1_pids[@]}" 2>/dev/null
for pid in "${ros1_pids[@]}"; do timeout 10 tail --pid="$pid" -f /dev/null; done
in_ns2() { local ns=$1; shift
  ip netns exec "$ns" env ROS_DOMAIN_ID=42 ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET ROS_STATIC_PEERS="$RA;$OA" \
    ROS_HOME="$out/ros2_home" ROS_LOG_DIR="$out/logs/ros2" "$root/tools/ros2_env.sh" "$@"; }
echo "multimachine: ROS 2: robot $RA (servo_sim), off-board $OA (TutorialServer, driver)"
in_ns2 $R servo_sim --ros-args --params-file "$root/config/ros2/tutorial.yaml" -p command_timeout:=$command_timeout \
  > "$out/logs/ros2_servo_sim.out" 2>&1 &
in_ns2 $O servo_server pid --ros-args --params-file "$root/config/ros2/tutorial.yaml" -p goal_tolerance:=0.05 \
  > "$out/logs/ros2_server.out" 2>&1 &
in_ns2 $O env MM_CUT_S="${MM_CUT_S:-5}" timeout 300 python "$root/tools/multimachine_ros2.py" "$relay_sock" \
  > "$out/ros2.json" 2> "$out/logs/ros2_driver.err"
ros2_rc=$?
{ /usr/bin/python3 - "$out/ros2.json" "$out/logs/ros2_servo_sim.out" "$command_timeout" "$ros2_rc" <<'PY'
import json, re, sys
report_path, sim_log, command_timeout, rc = sys.argv[1], sys.argv[2], float(sys.argv[3]), int(sys.argv[4])
try:
    r = json.load(open(report_path))
except ValueError:
    print('ROS 2: the driver gave no report (status %d)' % rc)
    sys.exit(1)
stops = [float(m.group(1)) for m in re.finditer(r'\[(\d+\.\d+)\] \[servo_sim\]: servo_sim: no command on /motor/servo',
                                                 open(sim_log).read())]
after = [t - r['cut_at_wall'] for t in stops if r['cut_at_wall'] <= t <= r['cut_at_wall'] + 1.0]
print('ROS 2 across the link (static peers %s; Fast DDS):' % 'and the subnet')
print('  goal before the cut: %s' % r['before_cut'])
print('  %g s cut mid-goal: the simulator\'s watchdog stopped the servo %s; the goal ended %s %s s after the cut'
      % (r['cut_s'], '%.2f s after the cut' % after[0] if after else 'NOT (no watchdog line within 1 s)',
         r['during_cut'], r['goal_ended_after_cut_s']))
print('  goal after the link came back: %s' % r['after_cut'])
ok = rc == 0 and bool(after) and r['during_cut'] == 'ABORTED'
print('ROS 2: %s' % ('PASS' if ok else 'FAIL'))
sys.exit(0 if ok else 1)
PY
} | tee -a "$out/report.txt"
ros2_ok=${PIPESTATUS[0]}
[ $drive_rc -eq 0 ] && [ $rc -eq 0 ] && [ $ros2_ok -eq 0 ] && exit 0 || exit 1
