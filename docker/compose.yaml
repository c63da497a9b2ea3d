# Both roles as two services on their own network (unicast between them, addresses from
# docker/deployment.compose.yaml):
#   docker compose -f docker/compose.yaml up --build
# Host networking instead (a real drone and ground station): run the images with
# --network host and the deployment file of the real machines (launch/deployment.yaml).
name: dvpf
services:
  drone:
    build: {context: .., dockerfile: docker/Dockerfile, target: drone}
    environment: {DVPF_HOST: drone, DVPF_DEPLOYMENT: /etc/dvpf/deployment.yaml}
    volumes: ["./deployment.compose.yaml:/etc/dvpf/deployment.yaml:ro"]
    networks: {dvpf_link: {ipv4_address: 198.18.0.1}}
    stop_signal: SIGINT
    stop_grace_period: 15s
  ground_station:
    build: {context: .., dockerfile: docker/Dockerfile, target: ground_station}
    environment: {DVPF_HOST: ground, DVPF_DEPLOYMENT: /etc/dvpf/deployment.yaml}
    volumes: ["./deployment.compose.yaml:/etc/dvpf/deployment.yaml:ro"]
    networks: {dvpf_link: {ipv4_address: 198.18.0.2}}
    stop_signal: SIGINT
    stop_grace_period: 15s
networks:
  dvpf_link:
    ipam: {config: [{subnet: 198.18.0.0/24}]}
