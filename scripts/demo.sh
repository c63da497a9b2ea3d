#!/usr/bin/env bash
# The DVPF end-to-end demo (run through `./dvpf demo`, which builds and sources install/).
#
#   1. simulated demonstrations: dvpf_sim dataset (seeded; goal-directed flights in random
#      obstacle worlds, a third with control noise; horizontal and vertical circles, half with
#      fans)
#   2. Table 1: transition kernels learned per condition (BP-RCNN), cosine of the expected
#      against the executed velocity; also on the real flights when ../shared is present
#   3. Table 2: reward learned by QMDP-RCNN IRL on circles, DVPF and vanilla rollouts
#   4. report: out/report.md (+ the JSON metrics and models beside it)
#
# Options: --out DIR (default out), --seed N (default 1), --small (quick dataset).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="$ROOT/out"
SEED=1
SMALL=()
while [ $# -gt 0 ]; do
  case "$1" in
    --out) OUT="$2"; shift 2 ;;
    --seed) SEED="$2"; shift 2 ;;
    --small) SMALL=(--small); shift ;;
    -h|--help) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "demo: unknown option '$1'" >&2; exit 2 ;;
  esac
done
REAL="${DVPF_REAL_FLIGHTS_DIR:-$ROOT/../shared/data/real_flights}"

step() { printf '\n[demo] %s\n' "$*" >&2; }

mkdir -p "$OUT"
rm -rf "$OUT/dataset" "$OUT/table1" "$OUT/table2"
mkdir -p "$OUT/table1" "$OUT/table2"
START=$(date +%s)

step "1/4 simulated demonstrations (seed $SEED)"
# Beside the paper's sets: whole flights per disturbance condition (src/dvpf_sim/README.md).
dvpf_sim dataset --seed "$SEED" --out "$OUT/dataset" "${SMALL[@]}" \
  --conditions clean,push,gain,drag_asymmetry,learnable,noise,lag --flights-per-condition 4

# Demonstration files of one condition, from the manifest.
select_demos() {  # kind-regex control_noise fans
  python3 - "$OUT/dataset/manifest.yaml" "$1" "$2" "$3" <<'EOF'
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
  [ ${#train[@]} -gt 0 ] || { echo "demo: no demonstrations for $name" >&2; return 0; }
  step "   Table 1 / $name: ${#train[@]} demonstrations, ${#eval[@]} held out"
  local held=()
  [ ${#eval[@]} -gt 0 ] && held=(--eval-demos "${eval[@]}")
  dvpf_learn transition --demos "${train[@]}" "${held[@]}" --out "$OUT/table1/$name.dvpf" \
    --json "$OUT/table1/$name.json" --log-level warn > "$OUT/table1/$name.txt"
  if [ -n "${SPEED_SCALED_PARAMS:-}" ]; then
    dvpf_learn transition --demos "${train[@]}" "${held[@]}" --params "$SPEED_SCALED_PARAMS" \
      --out "$OUT/table1/$name.scaled.dvpf" --json "$OUT/table1/$name.scaled.json" \
      --log-level warn > "$OUT/table1/$name.scaled.txt"
  fi
}
# The speed-scaled variant of every row (training.speed_scaled, see src/dvpf_io/config).
SPEED_SCALED_PARAMS="$OUT/table1/speed_scaled.yaml"
printf 'training:\n  speed_scaled: true\n' > "$SPEED_SCALED_PARAMS"

step "2/4 Table 1: learning transition kernels (BP-RCNN)"
cd "$OUT/dataset"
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
  step "   real flights not found at $REAL: skipping the real rows"
fi
cd "$ROOT"

step "3/4 Table 2: reward learning (QMDP-RCNN IRL) and rollouts, DVPF beside vanilla"
table2() {  # name transition-model reward-options files...
  local name="$1" model="$2" opts="$3"; shift 3
  step "   Table 2 / $name: $# demonstrations"
  # shellcheck disable=SC2086
  dvpf_learn reward --demos "$@" --transition "$model" --out "$OUT/table2/$name.policy" \
    --json "$OUT/table2/$name.train.json" --log-level warn $opts
  dvpf_learn evaluate --policy "$OUT/table2/$name.policy" --demos "$@" \
    --json "$OUT/table2/$name.json" --rollouts-csv "$OUT/table2/$name.rollouts.csv" \
    --log-level warn
}
mapfile -t circles < <(cd "$OUT/dataset" && select_demos 'circle_horizontal' false false)
(cd "$OUT/dataset" && table2 sim_circles "$OUT/table1/sim_no_noise.dvpf" "" "${circles[@]}")
if [ -f "$OUT/table1/real_no_fans.dvpf" ]; then
  # The dvpf_learn reward defaults (moving steps only), and the cruise phase only as in
  # table2_real_flights_test's second case.
  table2 real_no_fans "$OUT/table1/real_no_fans.dvpf" "" "$REAL"/circle_T[0-9].csv
  table2 real_no_fans_cruise "$OUT/table1/real_no_fans.dvpf" "--cruise-band 0.15" \
    "$REAL"/circle_T[0-9].csv
fi
# Policy files hold R, Q, V for both policies (about 60 MB each): keep the metrics only.
rm -f "$OUT"/table2/*.policy

step "4/4 report"
python3 "$ROOT/scripts/make_report.py" --out "$OUT" --seed "$SEED" \
  --seconds "$(( $(date +%s) - START ))"
step "done: $OUT/report.md"
