# The ground station: the learner service (trains from recorded flights, publishes the
# transition model and the policy field, latched, so the drone's planner gets them also after
# it restarts). Watch the drone with dvpf_topic (configured with --print-dds-env, see
# deployment.yaml).
#   dvpf_launch launch/ground_station.yaml --deployment launch/deployment.yaml --host ground
name: ground_station
dds: cyclonedds
stop_timeout_s: 5.0
nodes:
  - name: learner_service
    executable: dvpf_learner_service
    package: dvpf_learner
    params: params/ground_learner_service.yaml
    args: [--log-level, info]
    respawn: true        # a crashed training job must not stop the ground station
    respawn_limit: 3
    respawn_delay_s: 1.0
  # What crosses the link (the drone's topics as the ground receives them, and the ground's
  # own), a new bag at every start, in bags/ of the directory dvpf_launch runs in.
  - name: recorder
    executable: dvpf_bag
    package: dvpf_bag
    args: [record, --all, --output, "bags/ground_{host}_{time}", --status-period-s, "60",
           --log-level, info]
  # Monitoring: each node's heartbeat (up, LOST after 3 s, back, health) and the vehicle
  # status, an event line as it happens and the table every 10 s, in the launcher's output.
  - name: monitor
    executable: dvpf_topic
    package: dvpf_topic
    args: [monitor, --table-period-s, "10", --log-level, info]
