# The drone: the control loop stays on board, so a lost link to the ground station does not
# stop control (vehicle link, perception, belief tracker, planner flying the latched policy
# field, kept on disk for a reboot without the ground), and a recorder of everything on board.
# Start with the deployment file (see deployment.yaml):
#   dvpf_launch launch/drone.yaml --deployment launch/deployment.yaml --host drone
# Planner on the ground instead (a weak onboard computer): drone_planner_on_ground.yaml here
# and ground_station_with_planner.yaml on the ground (trade-off in docs/ARCHITECTURE.md).
name: drone
dds: cyclonedds
stop_timeout_s: 5.0
nodes:
  - name: vehicle_link
    executable: dvpf_vehicle_link
    package: dvpf_vehicle_link
    params: params/vehicle_link.yaml
    args: [--log-level, info]
  - name: perception
    executable: dvpf_perception
    package: dvpf_estimator
    args: [--log-level, info]
  - name: belief_tracker
    executable: dvpf_belief_tracker
    package: dvpf_estimator
    args: [--log-level, info]
  - name: planner
    executable: dvpf_planner
    package: dvpf_planner
    params: params/drone_planner.yaml
    args: [--log-level, info]
  # Everything on board, a new bag at every start (in bags/ of the directory dvpf_launch runs
  # in; rosbag2 layout, dvpf_bag info / play / export).
  - name: recorder
    executable: dvpf_bag
    package: dvpf_bag
    args: [record, --all, --output, "bags/drone_{host}_{time}", --status-period-s, "60",
           --log-level, info]
