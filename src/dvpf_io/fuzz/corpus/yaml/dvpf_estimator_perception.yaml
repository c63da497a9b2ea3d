# Default parameters of dvpf_perception (every key optional; see params.hpp).
node_name: perception
frame_id: world
heartbeat_hz: 1.0
config_file: ""          # dvpf_io DVPF config (the planning lattice); "" = built-in defaults
max_points: 1000000      # larger clouds are rejected whole
min_points: 1            # voxels with fewer points are left out
points_for_full: 4       # points for occupancy 1
dds:
  vendor: cyclonedds
  domain_id: 0
