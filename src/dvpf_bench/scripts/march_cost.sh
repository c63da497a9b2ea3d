#!/usr/bin/env bash
# What a portable -march baseline costs: builds dvpf_core_bench once per DVPF_MARCH value
# (default: native, x86-64-v3 (the docker images' baseline), x86-64 (no AVX at all)) from this
# checkout against the installed dvpf_cmake, then runs the kernels of every build in rounds
# (build 1, build 2, ..., again), so a background load falls on every build alike, and prints
# the median of each kernel per build and its ratio to the first.
#
#   march_cost.sh [--install DIR] [--build-dir DIR] [--marches "native x86-64-v3 x86-64"]
#                 [--rounds N] [--filter REGEX]
#
# A benchmark script, not a test (not part of ./dvpf test).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
install="$root/install"
build_dir="$root/build-march"
marches="native x86-64-v3 x86-64"
rounds=3
filter='BM_(PredictDenseThreads|BeliefStepSparse|BeliefStepDense|ValueIterationSweepDense|ValueIterationSweepSparse|ValueIterationAdjoint)'

usage() { sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --install) install="$2"; shift 2 ;;
    --build-dir) build_dir="$2"; shift 2 ;;
    --marches) marches="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --filter) filter="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "march_cost.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
[ -d "$install/dvpf_cmake" ] || { echo "march_cost.sh: $install/dvpf_cmake missing (./dvpf build)" >&2; exit 2; }
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "march_cost.sh: --rounds '$rounds': an integer >= 1" >&2; exit 2; }

mkdir -p "$build_dir"
for m in $marches; do
  b="$build_dir/$m"
  echo "[march_cost] building dvpf_core_bench with -march=$m in $b" >&2
  cmake -S "$root/src/dvpf_core" -B "$b" -DCMAKE_BUILD_TYPE=Release -DDVPF_MARCH="$m" \
    -DCMAKE_PREFIX_PATH="$install/dvpf_cmake;$install/dvpf_testing" -DDVPF_CORE_SANITIZER_TESTS=OFF > "$b.configure.log" 2>&1 ||
    { cat "$b.configure.log" >&2; exit 1; }
  cmake --build "$b" --target dvpf_core_bench -j "$(nproc)" > "$b.build.log" 2>&1 ||
    { tail -30 "$b.build.log" >&2; exit 1; }
done

for r in $(seq 1 "$rounds"); do
  for m in $marches; do
    echo "[march_cost] round $r/$rounds: -march=$m" >&2
    "$build_dir/$m/dvpf_core_bench" --benchmark_filter="$filter" --benchmark_format=json \
      --benchmark_min_time=0.5 > "$build_dir/$m.round$r.json"
  done
done

python3 - "$build_dir" "$rounds" $marches <<'PY'
import json, statistics, sys
build_dir, rounds, marches = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
times = {}  # (march, name) -> [real_time us]
for m in marches:
    for r in range(1, rounds + 1):
        with open(f"{build_dir}/{m}.round{r}.json") as f:
            for b in json.load(f)["benchmarks"]:
                unit = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[b["time_unit"]]
                times.setdefault((m, b["name"]), []).append(b["real_time"] * unit)
names = sorted({n for (_, n) in times})
print("| kernel | " + " | ".join(f"-march={m} (us)" for m in marches) + " | " +
      " | ".join(f"{m} / {marches[0]}" for m in marches[1:]) + " |")
print("|---" * (1 + 2 * len(marches) - 1) + "|")
for n in names:
    med = [statistics.median(times[(m, n)]) for m in marches]
    print(f"| {n} | " + " | ".join(f"{v:.0f}" for v in med) + " | " +
          " | ".join(f"{v / med[0]:.2f}" for v in med[1:]) + " |")
print(f"(median of {rounds} rounds, each a Google Benchmark run of min time 0.5 s)")
PY
