# dvpf_planner as the circle expert (demonstration collection).
node_name: planner
mode: expert
input: pose
control_rate_hz: 50.0
demo_file: ""              # e.g. demos/circle_001.csv (relative to this file)
