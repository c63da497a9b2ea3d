# dvpf_learner_service for launch/demo_system.yaml. Results go to output_dir relative to the
# launcher's working folder (demo.sh runs it in OUT/dds). The reward defaults are the
# dvpf_learn ones; demo.sh --quick asks for fewer epochs in its request.
node_name: learner_service
heartbeat_hz: 2.0
output_dir: learner_out
publish_field: dvpf
evaluate: {seeds: 1, seed: 1, start_noise_m: 0.05}
