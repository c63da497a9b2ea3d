#!/usr/bin/env bash
# The by-hand session of issue 12 as a script: vehicle link + belief tracker + planner + learner
# service on one vendor, transition and reward learned over DDS from two real flights, the
# learned field flown for SECONDS while `dvpf_topic echo dvpf/vehicle/pose` records the pose;
# then the counts: commands saturated / rejected by the vehicle link, failsafe events, commands
# shaped by the planner, demonstrated steps over the limits, and what the pose showed.
#
# Usage (after `source install/setup.bash`, from the repository root):
#   src/dvpf_vehicle_link/scripts/limits_session.sh VENDOR [DOMAIN|lease] [SECONDS]
# DOMAIN defaults to "lease": the script re-runs itself under dvpf_domain_lease, so it never
# shares a domain with a test suite or another session on the same host.
set -euo pipefail
vendor=${1:?cyclonedds or fastdds}
dom=${2:-lease}
secs=${3:-60}
if [ "$dom" = lease ]; then
  exec dvpf_domain_lease -- bash -c 'exec "$0" "$1" "$DVPF_DOMAIN_ID" "$2"' "$0" "$vendor" "$secs"
fi
flights=${DVPF_REAL_FLIGHTS_DIR:-../shared/data/real_flights}
[ -f "$flights/circle_T0.csv" ] || { echo "real flights not found at $flights (set DVPF_REAL_FLIGHTS_DIR)"; exit 2; }
flights=$(cd "$flights" && pwd)
tmp=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done; wait || true; }
trap cleanup EXIT
common=(--dds "$vendor" --domain-id "$dom")
dvpf_vehicle_link "${common[@]}" --params launch/params/vehicle_link.yaml > "$tmp/vl.log" 2>&1 & pids+=($!)
dvpf_belief_tracker "${common[@]}" > "$tmp/bt.log" 2>&1 & pids+=($!)
dvpf_planner "${common[@]}" > "$tmp/pl.log" 2>&1 & pids+=($!)
(cd "$tmp" && exec dvpf_learner_service "${common[@]}") > "$tmp/ls.log" 2>&1 & pids+=($!)
demos=("$flights/circle_T0.csv" "$flights/circle_T1.csv")
echo "--- $vendor, domain $dom: learning over DDS from ${demos[*]##*/}"
start=$(date +%s.%N)
dvpf_learner_client "${common[@]}" --kind transition --demos "${demos[@]}" > "$tmp/lt.log" 2>&1
mid=$(date +%s.%N)
dvpf_learner_client "${common[@]}" --kind reward --demos "${demos[@]}" > "$tmp/lr.log" 2>&1
end=$(date +%s.%N)
awk -v a="$start" -v b="$mid" -v c="$end" 'BEGIN { printf "transition %.1f s, reward %.1f s end to end\n", b - a, c - b }'
grep -E "limit_|limits_from_vehicle|demo_" "$tmp/lr.log" | sed 's/^/  /' || true
echo "--- flying the learned field for $secs s; dvpf_topic echo dvpf/vehicle/pose (CSV)"
timeout -s INT "$secs" dvpf_topic echo dvpf/vehicle/pose "${common[@]}" \
  --field header.stamp_ns x_m y_m z_m yaw_rad --csv > "$tmp/pose.csv" 2> "$tmp/echo.log" || true
dvpf_topic echo dvpf/vehicle/status "${common[@]}" --once \
  --field mode failsafe_active rejected_commands saturated_commands max_speed_xy_mps \
  max_speed_z_mps max_yaw_rate_radps
dvpf_topic hz dvpf/vehicle/cmd_vel "${common[@]}" --duration-s 3.2 | tail -1
cleanup
pids=()
echo "--- pose as dvpf_topic echo showed it ($(($(wc -l < "$tmp/pose.csv") - 1)) rows)"
head -3 "$tmp/pose.csv"
awk -F, 'NR > 2 { a0 = atan2(py + 0.1, px + 0.1); a1 = atan2($3 + 0.1, $2 + 0.1); d = a1 - a0;
  while (d > 3.14159265) d -= 6.28318531; while (d < -3.14159265) d += 6.28318531; sweep -= d;
  r = sqrt(($2 + 0.1)^2 + ($3 + 0.1)^2); rs += r; n++; if (r < rmin || n == 1) rmin = r; if (r > rmax) rmax = r;
  if ($4 < zmin || n == 1) zmin = $4; if ($4 > zmax) zmax = $4 }
  NR > 1 { px = $2; py = $3; if (NR == 2) t0 = $1; t1 = $1 }
  END { printf "  %.1f s of poses: %.1f laps clockwise around (-0.1, -0.1); radius mean %.2f m (%.2f..%.2f), z %.2f..%.2f m\n",
        (t1 - t0) * 1e-9, sweep / 6.28318531, rs / n, rmin, rmax, zmin, zmax }' "$tmp/pose.csv"
echo "--- vehicle link at exit"
grep -E "stopped by signal" "$tmp/vl.log" | grep -oE "commands [0-9]+ accepted \([0-9]+ saturated\) / [0-9]+ rejected|failsafe events [0-9]+" | sed 's/^/  /'
grep -cE "failsafe: (hold|landing)" "$tmp/vl.log" | sed 's/^/  failsafe log lines: /' || true
echo "--- planner at exit"
grep -oE "shaped to the vehicle limits [0-9]+ \(translation scaled [0-9]+, yaw rate clamped [0-9]+, acceleration limited [0-9]+\)|commands [0-9]+," "$tmp/pl.log" | sed 's/^/  /'
echo "logs in $tmp"
