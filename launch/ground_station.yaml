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
    args: [--log-level, info]
    respawn: true        # a crashed training job must not stop the ground station
    respawn_limit: 3
    respawn_delay_s: 1.0
