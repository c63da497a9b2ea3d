#!/usr/bin/env bash
# Entry point of the DVPF runtime images: sources the installed workspace and starts the
# role's launch file with the deployment's DDS configuration for this host.
#   docker run ... dvpf-drone [LAUNCH_FILE] [dvpf_launch options]
# DVPF_DEPLOYMENT (default /etc/dvpf/deployment.yaml) and DVPF_HOST select the deployment
# file and this host's name in it; without a deployment file the nodes use DDS defaults
# (multicast discovery on the container's network).
set -euo pipefail
set +u
# shellcheck disable=SC1091
source /dvpf/install/setup.bash
set -u
launch="${1:-launch/${DVPF_ROLE:-drone}.yaml}"
[ $# -gt 0 ] && shift
deployment="${DVPF_DEPLOYMENT:-/etc/dvpf/deployment.yaml}"
if [ -f "$deployment" ]; then
  exec dvpf_launch "$launch" --deployment "$deployment" --host "${DVPF_HOST:?DVPF_HOST names this host in the deployment}" "$@"
fi
echo "[entrypoint] no deployment file at $deployment: DDS defaults (multicast discovery)" >&2
exec dvpf_launch "$launch" "$@"
