# The on-board planner of launch/drone.yaml: flies the latched policy field from the belief
# tracker's beliefs, and keeps the field it flies on disk so a drone that reboots while the
# ground station is unreachable flies it again (paths relative to this file).
mode: dvpf
input: belief
field_cache: ../state/planner_field.cache
