# The drone without its planner (the planner runs on the ground station:
# ground_station_with_planner.yaml). Every command then crosses the link: a cut makes the
# vehicle link's watchdog hold, then land (vehicle_link.yaml failsafe), whatever the ground does.
#   dvpf_launch launch/drone_planner_on_ground.yaml --deployment launch/deployment.yaml --host drone
name: drone_planner_on_ground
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
