# dvpf_bag parameters (every key optional; --params FILE).
reader_depth: 1000        # record: keep-last depth of each raw reader
max_bag_size: 0           # record: split into the next file at this many bytes (0: never)
max_bag_duration_s: 0.0   # record: split after this many seconds (0: never)
wait_for_readers_s: 2.0   # play: wait for discovered readers to match before the first message
delay_s: 0.5              # play: then this long more (readers match a new writer a moment later)
clock_hz: 100.0           # play --clock: rate of the clock on dvpf/clock
dds: {vendor: cyclonedds, domain_id: 0}   # --dds / --domain-id / DVPF_DDS / DVPF_DOMAIN_ID win
