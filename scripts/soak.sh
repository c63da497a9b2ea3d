#!/usr/bin/env bash
# Soak run of the full closed loop (not a unit test): vehicle link (simulator, camera on),
# perception, belief tracker, planner (expert circles on beliefs, so every command goes
# through the tracker) and the learner service retraining the transition model every
# RETRAIN_S seconds (the tracker swaps models while flying), for DURATION_S at the normal rates.
#
#   scripts/soak.sh [--duration-s 1800] [--window-s 300] [--retrain-s 300] [--warmup-s 30]
#                   [--out DIR] [--install-base install] [--check]
#
# The 2-minute version runs in ./dvpf test (ctest dvpf_soak_2min: --duration-s 120 --window-s 60
# --retrain-s 60 --warmup-s 15 --check).
#
# Reports (DIR/report.txt): resident memory, open file descriptors and threads of every process
# at the start (after the warm-up) and at the end, pose -> command latency per window (median,
# p99, samples, unmatched commands), the vehicle link's dropped / rejected commands, command
# deadline misses and lagging steps, and failsafe events (hold / landing: 0 expected).
# --check makes the exit status 1 when a bound below is broken:
#   RSS growth per process <= max(16 MiB, 10 %); fds and threads end == start (+-2 threads);
#   median latency of every window <= 5 ms and p99 <= 50 ms; each window has samples;
#   no failsafe event, no dropped command (deadline misses, i.e. late commands, are reported;
#   they include the start-up before the first belief).
# Runs on a leased DDS domain id (dvpf_domain_lease), so it is safe beside test suites.
set -euo pipefail

duration=1800
window=300
retrain=300
warmup=30
out=""
base="install"
check=0
while [ $# -gt 0 ]; do
  case "$1" in
    --duration-s) duration="$2"; shift 2 ;;
    --window-s) window="$2"; shift 2 ;;
    --retrain-s) retrain="$2"; shift 2 ;;
    --warmup-s) warmup="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --install-base) base="$2"; shift 2 ;;
    --check) check=1; shift ;;
    -h|--help) sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "soak.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ -n "$out" ] || out="$root/out/soak"
mkdir -p "$out"
base="$(cd "$base" && pwd)"
bin() { echo "$base/$1/bin/$2"; }
for b in "dvpf_transport dvpf_domain_lease" "dvpf_vehicle_link dvpf_vehicle_link" \
         "dvpf_estimator dvpf_belief_tracker" "dvpf_estimator dvpf_perception" \
         "dvpf_planner dvpf_planner" "dvpf_latency dvpf_command_latency" \
         "dvpf_learner dvpf_learner_service" "dvpf_learner dvpf_learner_client" \
         "dvpf_sim dvpf_sim" "dvpf_topic dvpf_topic"; do
  # shellcheck disable=SC2086
  [ -x "$(bin $b)" ] || { echo "soak.sh: $(bin $b) missing (./dvpf build)" >&2; exit 2; }
done

# Re-exec on a leased domain (DVPF_DOMAIN_ID is then set for every node below).
if [ -z "${DVPF_SOAK_LEASED:-}" ]; then
  export DVPF_SOAK_LEASED=1
  exec "$(bin dvpf_transport dvpf_domain_lease)" -- "$0" --duration-s "$duration" \
    --window-s "$window" --retrain-s "$retrain" --warmup-s "$warmup" --out "$out" \
    --install-base "$base" \
    $([ "$check" -eq 1 ] && echo --check)
fi
dom="$DVPF_DOMAIN_ID"
export DVPF_DDS=cyclonedds
log() { printf '[soak %s] %s\n' "$(date -u +%H:%M:%S)" "$*" | tee -a "$out/report.txt" >&2; }
: > "$out/report.txt"
log "domain $dom, duration ${duration} s, windows of ${window} s, retrain every ${retrain} s, out $out"

# A demonstration for the learner: one simulated circle flight (seed 1), made once.
if [ ! -s "$out/demo/demos/circle_000.csv" ]; then
  "$(bin dvpf_sim dvpf_sim)" dataset --seed 1 --out "$out/demo" > "$out/dataset.log" 2>&1
fi
demo="$(ls "$out"/demo/demos/circle_*.csv | head -n 1)"

cat > "$out/vehicle_link.yaml" <<YAML
node_name: vehicle_link
rates: {camera_hz: 5}
camera: {width_px: 160, height_px: 120}
YAML
cat > "$out/planner.yaml" <<YAML
node_name: planner
mode: expert
input: belief
expert: {center_m: [0.0, 0.0, 1.0], radius_m: 0.8, speed_mps: 1.0, laps: 1000, land_at_end: false}
YAML
cat > "$out/learner.yaml" <<YAML
node_name: learner_service
output_dir: "$out/learner"
YAML

pids=()
names=()
start() {  # name exe args...
  local name="$1"; shift
  "$@" --domain-id "$dom" > "$out/$name.log" 2>&1 &
  pids+=($!)
  names+=("$name")
}
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  wait || true
}
trap cleanup EXIT
start vehicle_link "$(bin dvpf_vehicle_link dvpf_vehicle_link)" --params "$out/vehicle_link.yaml"
start perception "$(bin dvpf_estimator dvpf_perception)"
start belief_tracker "$(bin dvpf_estimator dvpf_belief_tracker)"
start planner "$(bin dvpf_planner dvpf_planner)" --params "$out/planner.yaml"
start learner_service "$(bin dvpf_learner dvpf_learner_service)" --params "$out/learner.yaml"

# proc PID -> "rss_kib fds threads"
sample() {
  local pid="$1" rss thr fds
  rss="$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null || echo -1)"
  thr="$(awk '/^Threads:/ {print $2}' "/proc/$pid/status" 2>/dev/null || echo -1)"
  fds="$(ls "/proc/$pid/fd" 2>/dev/null | wc -l)"
  echo "$rss $fds $thr"
}

# Ready: commands flow (20 of them through tracker and planner, at most 60 s), then a settling
# time before the start figures (caches, DDS discovery of the probe's readers, first model).
if ! "$(bin dvpf_topic dvpf_topic)" echo dvpf/vehicle/cmd_vel --domain-id "$dom" --wait-s 60 \
     --count 20 --timeout-s 60 --field header.stamp_ns > "$out/ready.log" 2>&1; then
  log "FAILED: no commands within 60 s (see $out/*.log)"
  for i in "${!pids[@]}"; do
    kill -0 "${pids[$i]}" 2>/dev/null ||
      log "${names[$i]} exited: $(tail -n 1 "$out/${names[$i]}.log")"
  done
  exit 1
fi
log "commands flow; settling ${warmup} s"
sleep "$warmup"
declare -A start_rss start_fds start_thr
for i in "${!pids[@]}"; do
  read -r r f t < <(sample "${pids[$i]}")
  start_rss[${names[$i]}]=$r; start_fds[${names[$i]}]=$f; start_thr[${names[$i]}]=$t
  log "start ${names[$i]}: rss ${r} KiB, fds $f, threads $t"
done

fail=0
bad() { log "BOUND BROKEN: $*"; fail=1; }
t0=$(date +%s)
next_retrain=$((t0 + retrain))
w=0
while [ $(( $(date +%s) - t0 )) -lt "$duration" ]; do
  w=$((w + 1))
  left=$(( duration - ($(date +%s) - t0) ))
  secs=$(( left < window ? left : window ))
  [ "$secs" -ge 5 ] || break
  # The latency probe runs the whole window; retraining requests go out meanwhile.
  "$(bin dvpf_latency dvpf_command_latency)" --domain-id "$dom" --duration-s "$secs" \
    > "$out/latency_$w.log" 2>&1 &
  probe=$!
  while kill -0 "$probe" 2>/dev/null; do
    if [ "$(date +%s)" -ge "$next_retrain" ]; then
      next_retrain=$(( $(date +%s) + retrain ))
      if "$(bin dvpf_learner dvpf_learner_client)" --domain-id "$dom" --kind transition \
           --demos "$demo" --timeout 600 > "$out/retrain_$w.log" 2>&1; then
        log "window $w: retrained the transition model ($(grep -o 'table1_all: [0-9.]*' "$out/retrain_$w.log" || true))"
      else
        bad "window $w: retraining failed (see $out/retrain_$w.log)"
      fi
    fi
    sleep 1
  done
  wait "$probe" || true
  line="$(grep -o 'samples.*' "$out/latency_$w.log" | tail -n 1 || true)"
  log "window $w (${secs} s): ${line:-no latency line}"
  med="$(sed -nE 's/.*median ([0-9.]+) us.*/\1/p' <<<"$line")"
  p99="$(sed -nE 's/.*p99 ([0-9.]+) us.*/\1/p' <<<"$line")"
  n="$(sed -nE 's/samples ([0-9]+).*/\1/p' <<<"$line")"
  [ -n "$n" ] && [ "$n" -gt 0 ] || bad "window $w: no latency samples"
  [ -n "$med" ] && awk -v m="$med" 'BEGIN {exit !(m <= 5000)}' || bad "window $w: median ${med:-?} us > 5 ms"
  [ -n "$p99" ] && awk -v m="$p99" 'BEGIN {exit !(m <= 50000)}' || bad "window $w: p99 ${p99:-?} us > 50 ms"
  for i in "${!pids[@]}"; do
    kill -0 "${pids[$i]}" 2>/dev/null || bad "${names[$i]} died (see $out/${names[$i]}.log)"
  done
done

for i in "${!pids[@]}"; do
  n="${names[$i]}"
  read -r r f t < <(sample "${pids[$i]}")
  log "end $n: rss ${r} KiB (start ${start_rss[$n]}), fds $f (start ${start_fds[$n]}), threads $t (start ${start_thr[$n]})"
  growth=$(( r - start_rss[$n] ))
  limit=$(( start_rss[$n] / 10 > 16384 ? start_rss[$n] / 10 : 16384 ))
  [ "$growth" -le "$limit" ] || bad "$n: rss grew by $growth KiB (> $limit KiB)"
  [ "$f" -eq "${start_fds[$n]}" ] || bad "$n: fds $f at the end, ${start_fds[$n]} at the start"
  [ $(( t - start_thr[$n] )) -le 2 ] && [ $(( start_thr[$n] - t )) -le 2 ] ||
    bad "$n: threads $t at the end, ${start_thr[$n]} at the start"
done
cleanup
trap - EXIT
vl="$(grep -o 'stopped by signal.*' "$out/vehicle_link.log" | tail -n 1 || true)"
log "vehicle link at exit: ${vl:-no exit line}"
failsafes="$(grep -c 'failsafe: ' "$out/vehicle_link.log" || true)"
log "failsafe events: $failsafes"
[ "${failsafes:-0}" -eq 0 ] || bad "failsafe events: $failsafes"
dropped="$(sed -nE 's/.* ([0-9]+) dropped, command deadlines missed ([0-9]+).*/\1 \2/p' <<<"$vl")"
if [ -n "$dropped" ]; then
  read -r d m <<<"$dropped"
  log "dropped commands $d, command deadlines missed $m"
  [ "$d" -eq 0 ] || bad "dropped commands: $d"
fi
if [ "$check" -eq 1 ] && [ "$fail" -ne 0 ]; then
  log "FAILED"
  exit 1
fi
log "done"
