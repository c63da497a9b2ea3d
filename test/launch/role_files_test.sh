#!/usr/bin/env bash
# The role files as shipped (launch/drone.yaml, launch/ground_station.yaml, their params) on one
# host: both start, the drone's vehicle link flies its simulator, the ground's monitor sees the
# drone's nodes and the vehicle status, each recorder writes a bag named by host and start
# time, and both launchers stop cleanly (exit 0) on SIGINT with every node exiting 0.
# Usage: role_files_test.sh REPO_LAUNCH_DIR (run under dvpf_domain_lease: DVPF_DOMAIN_ID set).
set -euo pipefail
launch_dir=${1:?usage: role_files_test.sh LAUNCH_DIR}
: "${DVPF_DOMAIN_ID:?run under dvpf_domain_lease}"
work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in "$work"/*.log; do echo "---- $f"; tail -n 30 "$f"; done; exit 1; }
# A copy, so the state folder (caches, persisted models) and the bags stay in the scratch folder.
cp -r "$launch_dir" "$work/launch"
cd "$work"
dvpf_launch launch/ground_station.yaml > ground.log 2>&1 & pids+=($!)
dvpf_launch launch/drone.yaml > drone.log 2>&1 & pids+=($!)
# Waits (at most $2 s) until file $1 contains the fixed string $3.
wait_for() {
  local deadline=$((SECONDS + $2))
  until grep -qF -- "$3" "$1"; do
    [ "$SECONDS" -lt "$deadline" ] || fail "'$3' not in $1 within $2 s"
    sleep 0.2
  done
}
for node in vehicle_link belief_tracker perception planner; do
  wait_for ground.log 60 "[monitor] node $node up"
done
wait_for ground.log 60 "[monitor] vehicle "
wait_for drone.log 60 "[recorder] [info] recording into bags/drone_"
wait_for ground.log 60 "[recorder] [info] recording into bags/ground_"
# Two seconds of flight (200 poses seen on the domain) before the drone stops.
timeout 60 dvpf_topic echo dvpf/vehicle/pose --count 200 --field header.stamp_ns > poses.log 2>&1 \
  || fail "200 poses not seen within 60 s"
kill -INT "${pids[1]}"; rc_drone=0; wait "${pids[1]}" || rc_drone=$?
# The ground's monitor sees the drone go: its nodes LOST within 3 s (5 s allowed).
wait_for ground.log 10 "[monitor] node vehicle_link LOST"
kill -INT "${pids[0]}"; rc_ground=0; wait "${pids[0]}" || rc_ground=$?
pids=()
[ "$rc_drone" -eq 0 ] || fail "drone launcher exit $rc_drone"
[ "$rc_ground" -eq 0 ] || fail "ground launcher exit $rc_ground"
grep -q "exiting with status 0" drone.log || fail "drone: a node did not exit 0"
grep -q "exiting with status 0" ground.log || fail "ground: a node did not exit 0"
n_poses=$(sed -nE 's/.*\[recorder\] \[info\] recorded .* dvpf\/vehicle\/pose=([0-9]+).*/\1/p' drone.log)
[ "${n_poses:-0}" -gt 100 ] || fail "the drone's bag holds ${n_poses:-no} poses"
grep -qE "\[recorder\] \[info\] recorded .* dvpf/vehicle/pose=[0-9]+" ground.log \
  || fail "the ground's bag holds no pose"
ls -d bags/drone_*_[0-9][0-9][0-9][0-9]_[0-9][0-9]_[0-9][0-9]-* bags/ground_*_[0-9][0-9][0-9][0-9]_* \
  > /dev/null || fail "bags not named by host and time: $(ls bags)"
echo "role files: drone bag $n_poses poses; $(grep -c '\[monitor\] node' ground.log) monitor events"
echo PASS
