# The nodes of `./dvpf demo` that stay up for the whole run (scripts/demo.sh starts this with
# dvpf_launch and stops it at the end or on Ctrl-C): belief tracker, perception, learner
# service. The vehicle link and the planner fly in a launch file that scripts/demo.sh writes
# per flight (OUT/dds/flights/NAME/flight.launch.yaml), so every flight starts from the same
# vehicle state.
#
# No dds / domain_id here: the nodes take DVPF_DDS and DVPF_DOMAIN_ID from the environment
# (demo.sh runs under dvpf_domain_lease and sets DVPF_DDS from --dds).
name: demo_system
stop_timeout_s: 10.0     # the learner service stops a running job after its epoch
nodes:
  - name: belief_tracker
    executable: dvpf_belief_tracker
    package: dvpf_estimator
    params: params/demo_belief_tracker.yaml
    args: [--log-level, info]
  - name: perception
    executable: dvpf_perception
    package: dvpf_estimator
    params: params/demo_perception.yaml
    args: [--log-level, info]
  - name: learner_service
    executable: dvpf_learner_service
    package: dvpf_learner
    params: params/demo_learner_service.yaml
    args: [--log-level, info]
