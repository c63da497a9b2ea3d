#!/usr/bin/env bash
# The DVPF end-to-end demo (run through `./dvpf demo`, which builds and sources install/).
#
# The distributed system on this host, over DDS (stages 1-9), then the offline tables:
#   1. system: dvpf_launch launch/demo_system.yaml (belief tracker, perception, learner service)
#      and a heartbeat monitor (dvpf_topic echo dvpf/heartbeat)
#   2. record: dvpf_bag record of every topic of the run (skipped only without dvpf_bag)
#   3. demonstrations: per flight, dvpf_launch of the vehicle link (simulator) + the planner in
#      expert mode (circle); the planner records what it sees on DDS (demo CSV); poses, status
#      and commands are echoed from DDS into CSV files
#   4. learn transition: dvpf_learner_client -> dvpf_learner_service over DDS (progress shown);
#      the service publishes the transition model (latched), the tracker takes it
#   5. learn reward: the same for the reward; the service publishes the policy field
#   6. DVPF flight: vehicle link + planner (mode dvpf, from the tracker's beliefs), recorded,
#      pose -> command latency measured
#   7. vanilla flight: the service publishes the vanilla field (plan request), planner vanilla
#   8. offline rollouts of the learned policy (dvpf_learn evaluate) and its HDF5 export
#   9. stop: the system stops (SIGINT through dvpf_launch)
#  10-12. offline: dvpf_sim dataset, Table 1 (BP-RCNN per condition), Table 2 (QMDP-RCNN IRL)
#  13. report: out/report.md and out/report.html (figures inline)
#
# Options: --out DIR (default out), --seed N (default 1), --quick (small data: one short
# demonstration, fewer epochs, the small offline dataset; was --small), --dds cyclonedds |
# fastdds | mixed (mixed: system nodes and tools on Cyclone DDS, flights on Fast DDS),
# --no-dds (offline tables and report only).
# A failing stage stops the demo with the stage's name and the reason. Ctrl-C stops every
# process the demo started (SIGINT through dvpf_launch, SIGKILL after a timeout).
set -uo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="$ROOT/out"
SEED=1
QUICK=0
DDS=cyclonedds
RUN_DDS=1
ARGS=("$@")
while [ $# -gt 0 ]; do
  case "$1" in
    --out) OUT="$2"; shift 2 ;;
    --seed) SEED="$2"; shift 2 ;;
    --quick|--small) QUICK=1; shift ;;
    --dds) DDS="$2"; shift 2 ;;
    --no-dds) RUN_DDS=0; shift ;;
    -h|--help) sed -n '2,26p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "demo: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
done
case "$DDS" in
  cyclonedds|fastdds) SYSTEM_DDS="$DDS"; FLIGHT_DDS="$DDS"; TOOLS_DDS="$DDS" ;;
  mixed) SYSTEM_DDS=cyclonedds; FLIGHT_DDS=fastdds; TOOLS_DDS=cyclonedds ;;
  *) echo "demo: --dds must be cyclonedds, fastdds or mixed (got '$DDS')" >&2; exit 2 ;;
esac
REAL="${DVPF_REAL_FLIGHTS_DIR:-$ROOT/../shared/data/real_flights}"
mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)"

# A DDS domain id of our own (two checkouts on one host must not meet on the wire): the
# whole demo runs under dvpf_domain_lease, which execs this script with DVPF_DOMAIN_ID set.
if [ "$RUN_DDS" = 1 ] && [ -z "${DVPF_DEMO_LEASED:-}" ]; then
  if ! command -v dvpf_domain_lease >/dev/null 2>&1; then
    echo "[demo] FAILED at stage \"setup\": dvpf_domain_lease not found (source install/setup.bash)" >&2
    exit 1
  fi
  export DVPF_DEMO_LEASED=1
  exec dvpf_domain_lease -- bash "$ROOT/scripts/demo.sh" "${ARGS[@]}"
fi
# Every process the demo starts inherits this token (the orphan check of the end-to-end test
# and the last-resort cleanup below look for it in /proc/PID/environ).
export DVPF_DEMO_RUN_ID="${DVPF_DEMO_RUN_ID:-demo-$$-$(date +%s%N)}"

if [ "$QUICK" = 1 ]; then
  EXPERT_FLIGHTS=1; EXPERT_LAPS=1; REWARD_EPOCHS=10; FLIGHT_S=12
  SMALL=(--small); MODE_NAME=quick
else
  EXPERT_FLIGHTS=2; EXPERT_LAPS=2; REWARD_EPOCHS=20; FLIGHT_S=30
  SMALL=(); MODE_NAME=full
fi
# The demonstrated circle: centre at the vehicle's start (0, 0, 1 m), 0.8 m radius, 1 m/s.
CIRCLE_YAML="expert: {center_m: [0.0, 0.0, 1.0], radius_m: 0.8, speed_mps: 1.0, laps: $EXPERT_LAPS, clockwise: true, land_at_end: false}"

DDS_DIR="$OUT/dds"
STAGES="$OUT/stages.tsv"
START_NS=$(date +%s%N)
N_STAGES=13
STAGE_NO=0
STAGE=""
STAGE_START_NS=0
STAGE_LOG=/dev/null

elapsed() { awk -v a="$START_NS" -v b="$(date +%s%N)" 'BEGIN { printf "%.1f", (b - a) / 1e9 }'; }
say() { printf '[demo %6ss] %s\n' "$(elapsed)" "$*" >&2; }

begin_stage() {  # name description
  STAGE_NO=$((STAGE_NO + 1))
  STAGE="$1"
  STAGE_START_NS=$(date +%s%N)
  STAGE_LOG="$OUT/logs/$(printf '%02d' "$STAGE_NO")_$1.log"
  : > "$STAGE_LOG"
  say "$STAGE_NO/$N_STAGES $1: $2"
  # Test hook (test/demo): a stage that fails on purpose, with the system running.
  [ "${DVPF_DEMO_FAIL_AT:-}" = "$1" ] && fail "injected failure (DVPF_DEMO_FAIL_AT=$1)"
  return 0
}
end_stage() {  # [status]
  local s
  s=$(awk -v a="$STAGE_START_NS" -v b="$(date +%s%N)" 'BEGIN { printf "%.1f", (b - a) / 1e9 }')
  printf '%s\t%s\t%s\t%s\n' "$STAGE_NO" "$STAGE" "$s" "${1:-ok}" >> "$STAGES"
  say "    ${1:-ok} ($s s)"
  STAGE=""
}
fail() {  # reason
  local s
  s=$(awk -v a="$STAGE_START_NS" -v b="$(date +%s%N)" 'BEGIN { printf "%.1f", (b - a) / 1e9 }')
  printf '%s\t%s\t%s\t%s\n' "$STAGE_NO" "${STAGE:-setup}" "$s" "failed" >> "$STAGES"
  printf '[demo %6ss] FAILED at stage "%s": %s\n' "$(elapsed)" "${STAGE:-setup}" "$*" >&2
  if [ -s "$STAGE_LOG" ]; then
    printf '[demo]   last lines of %s:\n' "$STAGE_LOG" >&2
    tail -n 12 "$STAGE_LOG" | sed 's/^/[demo]   | /' >&2
  fi
  exit 1
}
run() {  # command... (output to the stage log; a failure fails the stage)
  "$@" >> "$STAGE_LOG" 2>&1 || fail "'$*' exited with status $?"
}

# ---------------------------------------------------------------- processes
# Long-running processes are started with setsid: each is the leader of its own process
# group (Ctrl-C in the terminal reaches this script only, which stops them in order).
# dvpf_launch gives each node a process group of its own and stops them on SIGINT.
BG_PIDS=()
declare -A BG_NAME=()
start_bg() {  # name log command...
  local name="$1" log="$2"; shift 2
  setsid "$@" > "$log" 2>&1 < /dev/null &
  local pid=$!
  BG_PIDS+=("$pid")
  BG_NAME[$pid]="$name"
  LAST_PID=$pid
}
alive() { kill -0 "$1" 2>/dev/null; }
stop_bg() {  # pid [timeout_s]: SIGINT to its group, SIGKILL after the timeout; sets STOP_STATUS
  local pid="$1" timeout="${2:-15}" i=0
  STOP_STATUS=0
  if alive "$pid"; then
    kill -INT -- "-$pid" 2>/dev/null || kill -INT "$pid" 2>/dev/null
    while alive "$pid" && [ "$i" -lt $((timeout * 10)) ]; do
      # A zombie (exited, not yet reaped) counts as stopped.
      [ "$(awk '{print $3}' "/proc/$pid/stat" 2>/dev/null)" = Z ] && break
      sleep 0.1; i=$((i + 1))
    done
    if alive "$pid" && [ "$(awk '{print $3}' "/proc/$pid/stat" 2>/dev/null)" != Z ]; then
      say "    ${BG_NAME[$pid]:-$pid} did not stop in ${timeout} s: SIGKILL to its process group"
      kill -KILL -- "-$pid" 2>/dev/null || kill -KILL "$pid" 2>/dev/null
    fi
  fi
  wait "$pid" 2>/dev/null
  STOP_STATUS=$?
  local kept=()
  for p in "${BG_PIDS[@]}"; do [ "$p" != "$pid" ] && kept+=("$p"); done
  BG_PIDS=("${kept[@]}")
  return 0
}
# Processes carrying this run's token outside this script's own process group: nodes or
# tools whose launcher did not stop them (none, when dvpf_launch did its job).
token_orphans() {
  local f pid mine
  mine="$(awk '{print $5}' /proc/$$/stat)"
  {
    for f in /proc/[0-9]*/environ; do
      pid="${f#/proc/}"; pid="${pid%/environ}"
      [ "$(awk '{print $5}' "/proc/$pid/stat")" = "$mine" ] && continue
      tr '\0' '\n' < "$f" | grep -qx "DVPF_DEMO_RUN_ID=$DVPF_DEMO_RUN_ID" && echo "$pid"
    done
  } 2>/dev/null
  return 0
}
CLEANED=0
cleanup() {
  [ "$CLEANED" = 1 ] && return
  CLEANED=1
  local i pid
  for ((i = ${#BG_PIDS[@]} - 1; i >= 0; i--)); do
    stop_bg "${BG_PIDS[$i]}" 15
  done
  for pid in $(token_orphans); do
    say "    left over: pid $pid ($(tr '\0' ' ' < "/proc/$pid/cmdline" 2>/dev/null)): SIGKILL"
    kill -KILL "$pid" 2>/dev/null || true
  done
}
on_signal() {
  trap '' INT TERM
  say "interrupted (SIG$1) during stage \"${STAGE:-none}\": stopping everything the demo started"
  [ -n "$STAGE" ] && printf '%s\t%s\t%s\t%s\n' "$STAGE_NO" "$STAGE" "-" "interrupted" >> "$STAGES"
  cleanup
  say "stopped"
  exit 130
}
trap 'on_signal INT' INT
trap 'on_signal TERM' TERM
trap cleanup EXIT

wait_until() {  # timeout_s description command...: polls every 0.2 s; checks the launchers
  local timeout="$1" what="$2"; shift 2
  local deadline=$(( $(date +%s) + timeout ))
  until "$@"; do
    check_launchers
    [ "$(date +%s)" -lt "$deadline" ] || fail "timed out after ${timeout} s waiting for $what"
    sleep 0.2
  done
}
SYSTEM_PID=""
FLIGHT_PID=""
check_launchers() {
  if [ -n "$SYSTEM_PID" ] && ! alive "$SYSTEM_PID"; then
    wait "$SYSTEM_PID" 2>/dev/null; local st=$?
    SYSTEM_PID=""
    tail -n 15 "$DDS_DIR/system.log" >> "$STAGE_LOG"
    fail "the system launch (dvpf_launch launch/demo_system.yaml) exited with status $st: $(grep -m1 -E 'error|exited|died' "$DDS_DIR/system.log" || echo 'see dds/system.log')"
  fi
  if [ -n "$FLIGHT_PID" ] && ! alive "$FLIGHT_PID"; then
    wait "$FLIGHT_PID" 2>/dev/null; local st=$?
    FLIGHT_PID=""
    tail -n 15 "$FLIGHT_DIR/launch.log" >> "$STAGE_LOG"
    fail "the flight launch ($FLIGHT_DIR/flight.launch.yaml) exited with status $st: $(grep -m1 -E 'error|exited|died' "$FLIGHT_DIR/launch.log" || echo "see $FLIGHT_DIR/launch.log")"
  fi
}
heartbeat_from() {  # node [detail-substring]
  [ -f "$DDS_DIR/heartbeat.csv" ] || return 1
  if [ $# -gt 1 ]; then
    grep -F ",$1," "$DDS_DIR/heartbeat.csv" | grep -qF "$2"
  else
    grep -qF ",$1," "$DDS_DIR/heartbeat.csv"
  fi
}
csv_rows_at_least() { [ -f "$1" ] && [ "$(wc -l < "$1")" -gt "$2" ]; }

# ---------------------------------------------------------------- flights
# Records a topic from DDS into CSV (dvpf_topic echo).
# The type is given: the recorder starts before the flight's writers exist.
record_topic() {  # name topic type file fields...
  local name="$1" topic="$2" type="$3" file="$4"; shift 4
  start_bg "$name" "$file.err" env DVPF_DDS="$TOOLS_DDS" \
    bash -c 'f="$1"; shift; exec dvpf_topic echo "$@" > "$f"' _ "$file" \
    "$topic" --type "dvpf_msgs::$type" --wait-s 1 --csv --field "$@"
  REC_PIDS+=("$LAST_PID")
}

# One flight: vehicle link (fresh simulator at the start pose) + planner, from a launch file
# written for it. mode: expert | dvpf | vanilla.
fly() {  # name mode seconds(learned) | - (expert: until the expert is done)
  local name="$1" mode="$2" seconds="$3"
  FLIGHT_DIR="$DDS_DIR/flights/$name"
  mkdir -p "$FLIGHT_DIR"
  local input=belief extra=""
  if [ "$mode" = expert ]; then
    input=pose
    extra="demo_file: \"$FLIGHT_DIR/demo.csv\"
$CIRCLE_YAML"
  fi
  cat > "$FLIGHT_DIR/planner.yaml" <<EOF
# dvpf_planner for flight $name (written by scripts/demo.sh)
node_name: $name
heartbeat_hz: 2.0
mode: $mode
input: $input
$extra
EOF
  sed "s/^seed: .*/seed: $((SEED * 100 + ${#FLIGHTS[@]}))/" "$ROOT/launch/params/demo_vehicle_link.yaml" \
    > "$FLIGHT_DIR/vehicle_link.yaml"
  cat > "$FLIGHT_DIR/flight.launch.yaml" <<EOF
# Flight $name of ./dvpf demo (written by scripts/demo.sh; vehicle link parameters from
# launch/params/demo_vehicle_link.yaml): the vehicle link with the simulator and the planner
# in mode $mode.
name: flight_$name
dds: $FLIGHT_DDS
stop_timeout_s: 10.0
nodes:
  - name: vehicle_link
    executable: dvpf_vehicle_link
    package: dvpf_vehicle_link
    params: vehicle_link.yaml
    args: [--log-level, info]
  - name: planner
    executable: dvpf_planner
    package: dvpf_planner
    params: planner.yaml
    args: [--log-level, info]
EOF
  REC_PIDS=()
  record_topic "pose recorder" dvpf/vehicle/pose PoseStamped "$FLIGHT_DIR/pose.csv" \
    header.stamp_ns x_m y_m z_m yaw_rad
  record_topic "status recorder" dvpf/vehicle/status VehicleStatus "$FLIGHT_DIR/status.csv" \
    header.stamp_ns mode failsafe_active rejected_commands saturated_commands
  record_topic "command recorder" dvpf/vehicle/cmd_vel VelocityCommand "$FLIGHT_DIR/cmd_vel.csv" \
    header.stamp_ns vx_mps vy_mps vz_mps yaw_rate_radps
  record_topic "estimate recorder" dvpf/belief/estimate Odometry "$FLIGHT_DIR/estimate.csv" \
    header.stamp_ns x_m y_m z_m yaw_rad
  sleep 1.5  # the recorders' type lookup (--wait-s 1) and subscriptions
  start_bg "flight $name" "$FLIGHT_DIR/launch.log" \
    bash -c 'cd "$0" && exec dvpf_launch flight.launch.yaml' "$FLIGHT_DIR"
  FLIGHT_PID=$LAST_PID
  FLIGHTS+=("$name")
  wait_until 40 "poses from the vehicle link of flight $name" csv_rows_at_least "$FLIGHT_DIR/pose.csv" 10
  wait_until 60 "commands from the planner of flight $name" csv_rows_at_least "$FLIGHT_DIR/cmd_vel.csv" 5
  if [ "$mode" = expert ]; then
    wait_until 120 "the expert of flight $name to finish its circle" heartbeat_from "$name" "expert flight done"
  else
    local latency_s=$(( seconds > 6 ? seconds - 4 : 2 ))
    DVPF_DDS="$TOOLS_DDS" dvpf_command_latency --duration-s "$latency_s" \
      > "$FLIGHT_DIR/latency.txt" 2>> "$STAGE_LOG" &
    local probe=$!
    local end=$(( $(date +%s) + seconds ))
    while [ "$(date +%s)" -lt "$end" ]; do check_launchers; sleep 0.2; done
    wait "$probe" || say "    the latency probe exited with status $? (see $FLIGHT_DIR/latency.txt)"
  fi
  local pid=$FLIGHT_PID
  FLIGHT_PID=""
  stop_bg "$pid" 20
  [ "$STOP_STATUS" = 0 ] || say "    warning: flight $name: dvpf_launch exited with status $STOP_STATUS (a node had to be killed?)"
  for p in "${REC_PIDS[@]}"; do stop_bg "$p" 5; done
  local rows
  rows=$(( $(wc -l < "$FLIGHT_DIR/pose.csv") - 1 ))
  say "    flight $name: $rows poses, $(( $(wc -l < "$FLIGHT_DIR/cmd_vel.csv") - 1 )) commands recorded from DDS"
  [ "$rows" -gt 100 ] || fail "flight $name: only $rows poses recorded"
}

learner() {  # kind args...: dvpf_learner_client with its progress shown
  local kind="$1"; shift
  local log="$DDS_DIR/learner_$kind.log"
  DVPF_DDS="$SYSTEM_DDS" dvpf_learner_client --kind "$kind" --output-dir "$DDS_DIR/learner_out" \
    --timeout 900 "$@" > "$DDS_DIR/learner_$kind.out" 2> "$log" &
  local pid=$! shown=0 n
  while alive "$pid"; do
    check_launchers
    n=$(grep -c 'progress ' "$log" 2>/dev/null || true)
    if [ "${n:-0}" -gt "$shown" ]; then
      grep 'progress ' "$log" | sed -n "$((shown + 1)),${n}p" | sed -E 's/^.*progress /progress /' |
        while read -r line; do say "    $line"; done
      shown=$n
    fi
    sleep 0.3
  done
  wait "$pid"; local st=$?
  cat "$log" "$DDS_DIR/learner_$kind.out" >> "$STAGE_LOG"
  [ "$st" = 0 ] || fail "dvpf_learner_client --kind $kind exited with status $st: $(grep -m1 -iE 'error|fail' "$log" || echo "see $log")"
  say "    $(tr '\n' ' ' < "$DDS_DIR/learner_$kind.out" | cut -c1-200)"
}

rm -rf "$OUT/logs" "$OUT/figures"
mkdir -p "$OUT/logs"
: > "$STAGES"
printf 'mode\t%s\nseed\t%s\ndds\t%s\nsystem_dds\t%s\nflight_dds\t%s\ndomain_id\t%s\ncores\t%s\nstarted\t%s\n' \
  "$MODE_NAME" "$SEED" "$DDS" "${SYSTEM_DDS}" "${FLIGHT_DDS}" "${DVPF_DOMAIN_ID:-}" "$(nproc)" \
  "$(date -u +%Y-%m-%dT%H:%M:%SZ)" > "$OUT/run_info.tsv"
say "DVPF demo ($MODE_NAME, seed $SEED, DDS $DDS, domain ${DVPF_DOMAIN_ID:-none}, $(nproc) cores): $OUT"

FLIGHTS=()
DEMOS=()
if [ "$RUN_DDS" = 1 ]; then
  rm -rf "$DDS_DIR"
  mkdir -p "$DDS_DIR/flights"
  begin_stage system "dvpf_launch launch/demo_system.yaml (belief tracker, perception, learner service; $SYSTEM_DDS)"
  for exe in dvpf_launch dvpf_vehicle_link dvpf_planner dvpf_belief_tracker dvpf_perception \
             dvpf_learner_service dvpf_learner_client dvpf_topic dvpf_command_latency dvpf_learn; do
    command -v "$exe" >/dev/null 2>&1 || fail "$exe not found on PATH (source install/setup.bash after ./dvpf build)"
  done
  start_bg "heartbeat monitor" "$DDS_DIR/heartbeat.err" env DVPF_DDS="$TOOLS_DDS" \
    bash -c 'f="$1"; shift; exec dvpf_topic echo "$@" > "$f"' _ "$DDS_DIR/heartbeat.csv" \
    dvpf/heartbeat --type dvpf_msgs::Heartbeat --wait-s 1 --csv --field header.stamp_ns node_name health detail
  start_bg "system launch" "$DDS_DIR/system.log" env DVPF_DDS="$SYSTEM_DDS" \
    bash -c 'cd "$0" && exec dvpf_launch "$1"' "$DDS_DIR" "$ROOT/launch/demo_system.yaml"
  SYSTEM_PID=$LAST_PID
  for node in belief_tracker perception learner_service; do
    wait_until 60 "a heartbeat from $node" heartbeat_from "$node"
  done
  say "    heartbeats from belief_tracker, perception, learner_service (domain $DVPF_DOMAIN_ID)"
  end_stage

  begin_stage record "dvpf_bag record (every topic of the run)"
  # Record every topic of the run into OUT/dds/bag; `dvpf_bag info` of it goes into the
  # report (the e2e test checks the recorded poses, commands and policy field). Skipped only
  # in an install without dvpf_bag.
  if command -v dvpf_bag >/dev/null 2>&1; then
    start_bg "bag recorder" "$DDS_DIR/bag_record.log" env DVPF_DDS="$TOOLS_DDS" \
      dvpf_bag record --all -o "$DDS_DIR/bag"
    BAG_PID=$LAST_PID
    end_stage
  else
    BAG_PID=""
    say "    dvpf_bag is not installed: no bag of this run (the flights are recorded as CSV from DDS)"
    end_stage skipped
  fi

  begin_stage demonstrations "$EXPERT_FLIGHTS expert circle flight(s) of $EXPERT_LAPS lap(s) through the vehicle link ($FLIGHT_DDS)"
  for k in $(seq 1 "$EXPERT_FLIGHTS"); do
    fly "expert_$k" expert -
    [ -s "$FLIGHT_DIR/demo.csv" ] || fail "the expert of flight expert_$k wrote no demonstration"
    DEMOS+=("$FLIGHT_DIR/demo.csv")
    say "    demonstration $FLIGHT_DIR/demo.csv: $(( $(wc -l < "$FLIGHT_DIR/demo.csv") - 1 )) rows"
  done
  end_stage

  begin_stage learn_transition "dvpf_learner_client --kind transition (BP-RCNN on the learner service, over DDS)"
  learner transition --demos "${DEMOS[@]}"
  end_stage

  begin_stage learn_reward "dvpf_learner_client --kind reward (QMDP-RCNN IRL, $REWARD_EPOCHS epochs per policy, over DDS)"
  learner reward --demos "${DEMOS[@]}" --param "epochs=$REWARD_EPOCHS"
  end_stage

  begin_stage dvpf_flight "the planner flies the learned field (mode dvpf, from the tracker's beliefs) for $FLIGHT_S s"
  fly dvpf dvpf "$FLIGHT_S"
  end_stage

  begin_stage vanilla_flight "the vanilla field (plan request, field=vanilla), planner mode vanilla for $FLIGHT_S s"
  learner plan --param field=vanilla
  fly vanilla vanilla "$FLIGHT_S"
  end_stage

  begin_stage offline_rollouts "dvpf_learn evaluate on the policy learned over DDS; HDF5 export for the figures"
  run dvpf_learn evaluate --policy "$DDS_DIR/learner_out/policy.dvpf" --demos "${DEMOS[@]}" \
    --json "$DDS_DIR/offline_eval.json" --rollouts-csv "$DDS_DIR/offline_rollouts.csv" --log-level warn
  run dvpf_learn export --model "$DDS_DIR/learner_out/policy.dvpf" --out "$DDS_DIR/policy.h5"
  end_stage

  begin_stage stop "stopping the system (SIGINT through dvpf_launch)"
  if [ -n "$BAG_PID" ]; then
    stop_bg "$BAG_PID" 15
    dvpf_bag info "$DDS_DIR/bag" > "$DDS_DIR/bag_info.txt" 2>&1 || true
  fi
  pid=$SYSTEM_PID; SYSTEM_PID=""
  stop_bg "$pid" 20
  printf 'system_launch_exit\t%s\n' "$STOP_STATUS" >> "$OUT/run_info.tsv"
  [ "$STOP_STATUS" = 0 ] || say "    warning: the system launch exited with status $STOP_STATUS"
  for pid in "${BG_PIDS[@]}"; do stop_bg "$pid" 5; done
  end_stage
else
  rm -rf "$DDS_DIR"  # no DDS results of an earlier run in this report
  STAGE_NO=9
fi

# ---------------------------------------------------------------- offline tables
rm -rf "$OUT/dataset" "$OUT/table1" "$OUT/table2"
mkdir -p "$OUT/table1" "$OUT/table2"

begin_stage dataset "dvpf_sim dataset (seed $SEED${SMALL:+, small})"
# Beside the paper's sets: whole flights per disturbance condition (src/dvpf_sim/README.md).
run dvpf_sim dataset --seed "$SEED" --out "$OUT/dataset" "${SMALL[@]}" \
  --conditions clean,push,gain,drag_asymmetry,learnable,noise,lag --flights-per-condition 4
end_stage

# Demonstration files of one condition, from the manifest.
select_demos() {  # kind-regex control_noise fans
  /usr/bin/python3 - "$OUT/dataset/manifest.yaml" "$1" "$2" "$3" <<'EOF'
import re, sys
manifest, kind, noise, fans = sys.argv[1:]
for line in open(manifest):
    m = re.search(r"file: ([^,]+), kind: ([a-z_]+),.*control_noise: (\w+), fans: (\w+)", line)
    if m and re.fullmatch(kind, m.group(2)) and (noise == "any" or m.group(3) == noise) \
            and (fans == "any" or m.group(4) == fans):
        print(m.group(1))
EOF
}

learn_table1() {  # name files... [-- held-out files...]
  local name="$1"; shift
  local train=() eval=()
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do train+=("$1"); shift; done
  [ $# -gt 0 ] && shift
  eval=("$@")
  [ ${#train[@]} -gt 0 ] || { say "    no demonstrations for $name"; return 0; }
  say "    Table 1 / $name: ${#train[@]} demonstrations, ${#eval[@]} held out"
  local held=()
  [ ${#eval[@]} -gt 0 ] && held=(--eval-demos "${eval[@]}")
  dvpf_learn transition --demos "${train[@]}" "${held[@]}" --out "$OUT/table1/$name.dvpf" \
    --json "$OUT/table1/$name.json" --log-level warn > "$OUT/table1/$name.txt" 2>> "$STAGE_LOG" ||
    fail "dvpf_learn transition for Table 1 / $name exited with status $?"
  if [ -n "${SPEED_SCALED_PARAMS:-}" ]; then
    dvpf_learn transition --demos "${train[@]}" "${held[@]}" --params "$SPEED_SCALED_PARAMS" \
      --out "$OUT/table1/$name.scaled.dvpf" --json "$OUT/table1/$name.scaled.json" \
      --log-level warn > "$OUT/table1/$name.scaled.txt" 2>> "$STAGE_LOG" ||
      fail "dvpf_learn transition (speed-scaled) for Table 1 / $name exited with status $?"
  fi
}
# The speed-scaled variant of every row (training.speed_scaled, see src/dvpf_io/config).
SPEED_SCALED_PARAMS="$OUT/table1/speed_scaled.yaml"
printf 'training:\n  speed_scaled: true\n' > "$SPEED_SCALED_PARAMS"

begin_stage table1 "Table 1: transition kernels per condition (BP-RCNN, offline)"
cd "$OUT/dataset" || fail "no dataset folder"
mapfile -t sim_clean < <(select_demos 'goal_directed|circle_horizontal|circle_vertical' false false)
mapfile -t sim_noise < <(select_demos 'goal_directed' true any)
mapfile -t sim_fans < <(select_demos 'circle_horizontal|circle_vertical' any true)
learn_table1 sim_no_noise "${sim_clean[@]}"
learn_table1 sim_control_noise "${sim_noise[@]}"
learn_table1 sim_fans "${sim_fans[@]}"
# Whole flights: train on flights 0..n-2 of a condition, score on the last (held out).
for cond in clean push gain drag_asymmetry learnable noise lag; do
  mapfile -t flights < <(ls demos/"${cond}"_[0-9][0-9][0-9].csv 2>/dev/null)
  n=${#flights[@]}
  [ "$n" -ge 2 ] || continue
  learn_table1 "sim_whole_$cond" "${flights[@]:0:$((n - 1))}" -- "${flights[$((n - 1))]}"
done
if compgen -G "$REAL/circle_T[0-9].csv" >/dev/null; then
  learn_table1 real_no_fans "$REAL"/circle_T[0-9].csv
  # Held out: T4 scored by a model learned on T0..T3 (executed velocity as action: the cosine
  # is not evidence there, see the report).
  learn_table1 real_heldout_T4 "$REAL"/circle_T[0-3].csv -- "$REAL"/circle_T4.csv
else
  say "    real flights not found at $REAL: skipping the real rows"
fi
cd "$ROOT" || exit 1
end_stage

begin_stage table2 "Table 2: reward learning (QMDP-RCNN IRL) and rollouts, DVPF beside vanilla (offline)"
table2() {  # name transition-model reward-options files...
  local name="$1" model="$2" opts="$3"; shift 3
  say "    Table 2 / $name: $# demonstrations"
  # shellcheck disable=SC2086
  dvpf_learn reward --demos "$@" --transition "$model" --out "$OUT/table2/$name.policy" \
    --json "$OUT/table2/$name.train.json" --log-level warn $opts >> "$STAGE_LOG" 2>&1 ||
    fail "dvpf_learn reward for Table 2 / $name exited with status $?"
  dvpf_learn evaluate --policy "$OUT/table2/$name.policy" --demos "$@" \
    --json "$OUT/table2/$name.json" --rollouts-csv "$OUT/table2/$name.rollouts.csv" \
    --log-level warn >> "$STAGE_LOG" 2>&1 ||
    fail "dvpf_learn evaluate for Table 2 / $name exited with status $?"
}
mapfile -t circles < <(cd "$OUT/dataset" && select_demos 'circle_horizontal' false false)
(cd "$OUT/dataset" && table2 sim_circles "$OUT/table1/sim_no_noise.dvpf" "" "${circles[@]}") || exit 1
if [ -f "$OUT/table1/real_no_fans.dvpf" ]; then
  # The dvpf_learn reward defaults (moving steps only), and the cruise phase only as in
  # table2_real_flights_test's second case.
  table2 real_no_fans "$OUT/table1/real_no_fans.dvpf" "" "$REAL"/circle_T[0-9].csv
  table2 real_no_fans_cruise "$OUT/table1/real_no_fans.dvpf" "--cruise-band 0.15" \
    "$REAL"/circle_T[0-9].csv
fi
# Policy files hold R, Q, V for both policies (about 60 MB each): keep the metrics only.
rm -f "$OUT"/table2/*.policy
end_stage

begin_stage report "out/report.md and out/report.html (matplotlib figures)"
run /usr/bin/python3 "$ROOT/scripts/make_report.py" --out "$OUT" --seed "$SEED" --seconds "$(elapsed)"
end_stage
# Once more with the report stage's own time in the stage table (the figures are reused).
/usr/bin/python3 "$ROOT/scripts/make_report.py" --out "$OUT" --seed "$SEED" --seconds "$(elapsed)" \
  --reuse-figures >> "$STAGE_LOG" 2>&1 || fail "make_report.py --reuse-figures failed"
say "done in $(elapsed) s: $OUT/report.md, $OUT/report.html"
