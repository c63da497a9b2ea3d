# The deployment of docker/compose.yaml (the two services' addresses on its network).
name: compose
multicast: false            # many field networks (Wi-Fi links, radios) drop multicast
participants_per_host: 32   # DDS participants (nodes + tools) one host may run
hosts:
  - {name: drone, address: 198.18.0.1, role: drone}
  - {name: ground, address: 198.18.0.2, role: ground_station}
