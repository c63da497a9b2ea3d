# The deployment: which hosts run DVPF and where the others reach them. dvpf_launch generates
# each host's DDS configuration from it (unicast peers, no multicast, both vendors):
#   drone:           dvpf_launch launch/drone.yaml --deployment launch/deployment.yaml --host drone
#   ground station:  dvpf_launch launch/ground_station.yaml --deployment launch/deployment.yaml --host ground
#   a tool on a host: eval "$(dvpf_launch --deployment launch/deployment.yaml --host ground \
#                        --dds-config-dir ~/.dvpf/dds --print-dds-env)"; dvpf_topic list
# Replace the addresses with your machines' (the ones below are from the benchmarking range
# 198.18.0.0/15 that the two-host tests use). Format: src/dvpf_launch/include/dvpf/launch/deployment.hpp
name: lab
multicast: false            # many field networks (Wi-Fi links, radios) drop multicast
participants_per_host: 32   # DDS participants (nodes + tools) one host may run
hosts:
  - {name: drone, address: 198.18.0.1, role: drone}
  - {name: ground, address: 198.18.0.2, role: ground_station}
# The box the vehicle link keeps the vehicle in whatever it is commanded (world frame, metres);
# dvpf_launch gives it to every node as DVPF_GEOFENCE. The lab's flyable volume (here the
# simulator's arena).
geofence: {min_m: [-2.5, -2.5, 0.0], max_m: [2.5, 2.5, 2.0]}
