# One host, simulated vehicle: vehicle link (simulator) + belief tracker + planner + learner
# service on loopback.   dvpf_launch launch/sim_single_host.yaml   (Ctrl-C stops all)
# Format: src/dvpf_launch/include/dvpf/launch/launch_file.hpp. Executables are found on PATH
# or in the colcon install prefixes; a missing one is reported before anything starts.
name: sim_single_host
dds: cyclonedds          # DVPF_DDS for every node (cyclonedds | fastdds)
domain_id: 0             # DVPF_DOMAIN_ID for every node
stop_timeout_s: 5.0      # SIGINT, then SIGKILL after this long
nodes:
  - name: vehicle_link
    executable: dvpf_vehicle_link
    package: dvpf_vehicle_link
    params: params/vehicle_link.yaml
    args: [--log-level, info]
  - name: belief_tracker
    executable: dvpf_belief_tracker
    package: dvpf_estimator
    args: [--log-level, info]
  - name: planner
    executable: dvpf_planner
    package: dvpf_planner
    args: [--log-level, info]
  - name: learner_service
    executable: dvpf_learner_service
    package: dvpf_learner
    args: [--log-level, info]
    respawn: true        # a crashed training job must not take the vehicle down
    respawn_limit: 3
    respawn_delay_s: 1.0
