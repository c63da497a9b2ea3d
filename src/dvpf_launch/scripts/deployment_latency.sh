#!/usr/bin/env bash
# Pose -> velocity-command latency of a deployment: on one host (loopback) against across two
# hosts (network namespaces joined by a veth pair, multicast off, unicast discovery from a
# deployment file), each without and with DDS Security, in one run, per vendor.
#
#   sudo deployment_latency.sh [--install DIR] [--seconds S] [--vendors "cyclonedds fastdds"]
#                              [--out DIR]
#
# The loop is the vehicle link (simulator, 100 Hz poses) and the planner (the circle expert
# on poses: one DDS hop each way, no filter step, so the figure is the middleware's). The
# probe (dvpf_command_latency) runs beside the vehicle link on the drone and matches each
# command to the pose whose stamp it carries, both received on its steady clock: the command's
# way back to the drone, compute and the pose's way to the planner.
#   loopback: planner on the drone (both on the drone's loopback)
#   veth:     planner on the ground (the pose crosses the veth, and the command back)
# Secure runs use dvpf_keystore identities (vehicle_link, planner with the command role, the
# probe) and the deployment's governance (discovery and data encrypted on every topic).
# Needs root (network namespaces); prints one table row per run, medians and p99 in us.
# A benchmark script, not a test: run it on an idle machine (it is not part of ./dvpf test).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
install="$root/install"
seconds=20
vendors="cyclonedds fastdds"
out=""

usage() { sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --install) install="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --vendors) vendors="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "deployment_latency.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
[ "$(id -u)" -eq 0 ] || { echo "deployment_latency.sh: needs root (network namespaces)" >&2; exit 2; }
[[ "$seconds" =~ ^[0-9]+$ ]] && [ "$seconds" -ge 5 ] ||
  { echo "deployment_latency.sh: --seconds '$seconds': an integer >= 5" >&2; exit 2; }
bin() { echo "$install/$1/bin/$2"; }
for exe in "dvpf_vehicle_link dvpf_vehicle_link" "dvpf_planner dvpf_planner" \
           "dvpf_latency dvpf_command_latency" "dvpf_launch dvpf_launch" \
           "dvpf_launch dvpf_keystore" "dvpf_transport dvpf_domain_lease"; do
  set -- $exe
  [ -x "$(bin "$1" "$2")" ] || { echo "deployment_latency.sh: $(bin "$1" "$2") missing (./dvpf build)" >&2; exit 2; }
done

# The DDS domain id: leased for the whole run (secure governance covers ids 0..230).
if [ -z "${DVPF_LATENCY_LEASED:-}" ]; then
  again=(--install "$install" --seconds "$seconds" --vendors "$vendors")
  [ -n "$out" ] && again+=(--out "$out")
  DVPF_LATENCY_LEASED=1 DVPF_TEST_DOMAINS=1-230 exec "$(bin dvpf_transport dvpf_domain_lease)" -- \
    "$0" "${again[@]}"
fi
domain=$DVPF_DOMAIN_ID

id=$$
dr="dvpf-lat$id-a" gr="dvpf-lat$id-b"
work="${out:-$(mktemp -d)}"
mkdir -p "$work"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  ip netns del "$dr" 2>/dev/null || true
  ip netns del "$gr" 2>/dev/null || true
}
trap cleanup EXIT
trap 'exit 130' INT TERM

ip netns add "$dr"
ip netns add "$gr"
ip link add "va$id" type veth peer name "vb$id"
ip link set "va$id" netns "$dr"
ip link set "vb$id" netns "$gr"
ip -n "$dr" addr add 198.18.0.1/24 dev "va$id"
ip -n "$gr" addr add 198.18.0.2/24 dev "vb$id"
for ns_dev in "$dr va$id" "$gr vb$id"; do
  set -- $ns_dev
  ip -n "$1" link set "$2" multicast off
  ip -n "$1" link set "$2" up
  ip -n "$1" link set lo up
done

cat > "$work/deployment.yaml" <<YAML
name: latency
participants_per_host: 8
hosts:
  - {name: drone, address: 198.18.0.1, role: drone}
  - {name: ground, address: 198.18.0.2, role: ground_station}
YAML
printf 'mocap: {dropout_probability: 0.0}\ninitial_pose: {x_m: 0.8, y_m: 0.0, z_m: 1.0, yaw_rad: 0.0}\n' \
  > "$work/vehicle_link.yaml"
cat > "$work/planner.yaml" <<YAML
mode: expert
input: pose
expert: {center_m: [0.0, 0.0, 1.0], radius_m: 0.8, speed_mps: 0.5, laps: 1000, land_at_end: false}
YAML
keys="$work/keys"
if [ ! -d "$keys" ]; then
  "$(bin dvpf_launch dvpf_keystore)" init "$keys" > /dev/null
  "$(bin dvpf_launch dvpf_keystore)" identity "$keys" vehicle_link > /dev/null
  "$(bin dvpf_launch dvpf_keystore)" identity "$keys" planner command > /dev/null
  "$(bin dvpf_launch dvpf_keystore)" identity "$keys" latency_probe > /dev/null
fi

# The environment (VAR=value lines) a process on HOST gets from the deployment file.
dds_env() {  # host tag [identity]
  local args=(--deployment "$work/deployment.yaml" --host "$1" --dds-config-dir "$work/env_$2"
              --print-dds-env)
  [ -n "${3:-}" ] && args+=(--security "$keys" --identity "$3")
  "$(bin dvpf_launch dvpf_launch)" "${args[@]}" | sed -n "s/^export \([A-Z_]*\)='\(.*\)'$/\1=\2/p"
}
# Starts a node in a namespace with its deployment environment; appends the pid.
start() {  # ns host vendor domain tag identity|"" log exe args...
  local ns=$1 host=$2 vendor=$3 domain=$4 tag=$5 ident=$6 log=$7
  shift 7
  mapfile -t env < <(dds_env "$host" "$tag" "$ident")
  ip netns exec "$ns" env "${env[@]}" "$@" --dds "$vendor" --domain-id "$domain" > "$log" 2>&1 &
  pids+=($!)
}


printf '| vendor | placement | security | commands | median us | p90 us | p99 us | max us |\n'
printf '|---|---|---|---|---|---|---|---|\n'
for vendor in $vendors; do
  for placement in loopback veth; do
    for security in off on; do
      tag="${vendor}_${placement}_${security}"
      planner_ns=$dr planner_host=drone
      [ "$placement" = veth ] && planner_ns=$gr planner_host=ground
      vl_id="" pl_id="" pr_id=""
      [ "$security" = on ] && vl_id=vehicle_link pl_id=planner pr_id=latency_probe
      pids=()
      start "$dr" drone "$vendor" "$domain" "vl_$tag" "$vl_id" "$work/vl_$tag.log" \
        "$(bin dvpf_vehicle_link dvpf_vehicle_link)" --params "$work/vehicle_link.yaml"
      # The probe's pose reader is matched before the planner's, so on one host the pose reaches
      # the probe first (a command that came back before the probe saw its pose would not be
      # matched: the fastest samples would be lost).
      mapfile -t env < <(dds_env drone "pr_$tag" "$pr_id")
      ip netns exec "$dr" env "${env[@]}" "$(bin dvpf_latency dvpf_command_latency)" \
        --dds "$vendor" --domain-id "$domain" --warmup-s 4 --duration-s $((seconds + 4)) \
        > "$work/probe_$tag.log" 2>&1 &
      probe=$!
      sleep 1  # the probe's readers first (a benchmark script: no condition to wait on here)
      start "$planner_ns" "$planner_host" "$vendor" "$domain" "pl_$tag" "$pl_id" "$work/pl_$tag.log" \
        "$(bin dvpf_planner dvpf_planner)" --params "$work/planner.yaml"
      if wait "$probe"; then
        row=$(python3 - "$work/probe_$tag.log" <<'PY'
import re, sys
t = open(sys.argv[1]).read()
def f(name):
    m = re.search(r"\b" + name + r" ([0-9.]+) (us|ms)", t)
    if not m: return "?"
    v = float(m.group(1)) * (1000.0 if m.group(2) == "ms" else 1.0)
    return f"{v:.0f}"
n = re.search(r"samples ([0-9]+)", t)
print(" | ".join([n.group(1) if n else "?", f("median"), f("p90"), f("p99"), f("max")]))
PY
)
      else
        row="no command matched (see $work/probe_$tag.log) | | | | "
      fi
      printf '| %s | %s | %s | %s |\n' "$vendor" "$placement" "$security" "$row"
      for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
      wait "${pids[@]}" 2>/dev/null || true
      pids=()
    done
  done
done
echo "logs: $work"
