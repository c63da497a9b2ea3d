#!/usr/bin/env bash
# Pose -> velocity-command latency of the running loop vehicle link -> belief tracker -> planner
# (expert mode on beliefs) on loopback, beside Cyclone's ddsperf round trip measured in the
# same run. Usage: latency_evidence.sh INSTALL_BASE [SECONDS] [DOMAIN]
set -euo pipefail
base=${1:?install base, e.g. install_nodes}
secs=${2:-20}
dom=${3:-160}
bin() { echo "$base/$1/bin/$2"; }
tmp=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done; wait || true; }
trap cleanup EXIT
cat > "$tmp/planner.yaml" <<YAML
mode: expert
input: belief
expert: {center_m: [0.0, 0.0, 1.0], radius_m: 0.8, speed_mps: 1.0, laps: 50, land_at_end: false}
YAML
printf 'mocap: {dropout_probability: 0.0}\n' > "$tmp/vl.yaml"
"$(bin dvpf_vehicle_link dvpf_vehicle_link)" --domain-id "$dom" --params "$tmp/vl.yaml" 2> "$tmp/vl.log" & pids+=($!)
# The probe before the planner: its pose reader is matched first, so on this host a pose
# reaches the probe before the planner answers it (started last, a fast command could come
# back before the probe's copy of its pose and be dropped unmatched: the fastest samples lost).
"$(bin dvpf_latency dvpf_command_latency)" --domain-id "$dom" --warmup-s 4 --duration-s "$((secs + 4))" &
probe=$!
sleep 1
"$(bin dvpf_estimator dvpf_belief_tracker)" --domain-id "$dom" 2> "$tmp/bt.log" & pids+=($!)
"$(bin dvpf_planner dvpf_planner)" --domain-id "$dom" --params "$tmp/planner.yaml" 2> "$tmp/pl.log" & pids+=($!)
wait "$probe"
echo "--- ddsperf ping/pong (Cyclone, loopback, domain $((dom + 1)), 10 s, listener mode, max rate)"
ddsperf -i $((dom + 1)) -D 12 pong > "$tmp/pong.log" 2>&1 &
pong=$!
ddsperf -i $((dom + 1)) -D 10 ping 2>&1 | grep -E "mean|min" | tail -3 || true
wait $pong || true
echo "--- ddsperf ping at 100 Hz (idle wake-ups, like the 100 Hz pose stream)"
ddsperf -i $((dom + 2)) -D 12 pong > "$tmp/pong2.log" 2>&1 &
pong=$!
ddsperf -i $((dom + 2)) -D 10 ping 100Hz 2>&1 | grep -E "mean|min" | tail -3 || true
wait $pong || true
