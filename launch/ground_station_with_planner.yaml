# The ground station with the planner (for drone_planner_on_ground.yaml on the drone).
#   dvpf_launch launch/ground_station_with_planner.yaml --deployment launch/deployment.yaml --host ground
name: ground_station_with_planner
dds: cyclonedds
stop_timeout_s: 5.0
nodes:
  - name: learner_service
    executable: dvpf_learner_service
    package: dvpf_learner
    args: [--log-level, info]
    respawn: true
    respawn_limit: 3
    respawn_delay_s: 1.0
  - name: planner
    executable: dvpf_planner
    package: dvpf_planner
    args: [--log-level, info]
