# dvpf_belief_tracker for launch/demo_system.yaml: the nominal model until the learner
# service publishes the learned one (latched).
node_name: belief_tracker
heartbeat_hz: 2.0
