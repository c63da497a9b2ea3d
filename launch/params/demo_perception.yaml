# dvpf_perception for launch/demo_system.yaml (cloud from the vehicle link's camera).
node_name: perception
heartbeat_hz: 2.0
