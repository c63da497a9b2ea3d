# dvpf_topic parameters (every key optional; --params FILE).
wait_s: 2.0          # how long list / info / echo / pub wait for discovery
max_elements: 8      # echo: sequence elements shown before "..." (0: all)
window: 100          # hz / bw: samples in the statistics window
dds: {vendor: cyclonedds, domain_id: 0}   # --dds / --domain-id / DVPF_DDS / DVPF_DOMAIN_ID win
