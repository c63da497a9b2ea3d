# DVPF images, one per role, from one multi-stage build (Debian 12):
#
#   docker build -f docker/Dockerfile --target drone -t dvpf-drone .
#   docker build -f docker/Dockerfile --target ground_station -t dvpf-ground .
#   docker compose -f docker/compose.yaml up        # both roles on their own network
#
# Stage `build` builds the workspace with the same script as the README (./dvpf), for a
# stated CPU baseline instead of the build host's (-march=native would make an image that
# dies with SIGILL on an older CPU): DVPF_MARCH, default x86-64-v3 (Haswell and later; for an
# arm64 drone computer build natively on arm64 with DVPF_MARCH=armv8-a, see README); the VI
# sweep picks its AVX-512 variant at run time where the CPU has it (its cost measured in
# src/dvpf_bench/README.md, "What a portable CPU baseline costs"). Stage
# `runtime` holds only the installed workspace plus the Debian runtime packages it links
# (docker/runtime-packages.txt). The install keeps the path it was built at (/dvpf/install):
# colcon's per-package prefixes find each other by absolute RPATH.
#
# No Docker engine runs on the development machines: what CI exercises instead is the
# runtime stage's promise (ctest dvpf_runtime_stage_is_complete: every installed ELF file
# resolves its libraries with an empty environment, every library it links comes from a
# package in runtime-packages.txt, every executable answers --help). The images themselves
# have not been built here.
ARG DEBIAN=debian:12

FROM ${DEBIAN} AS build
ARG DVPF_MARCH=x86-64-v3
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /dvpf
COPY . /dvpf
RUN ./dvpf deps && DVPF_JOBS="$(nproc)" ./dvpf build -DDVPF_MARCH=${DVPF_MARCH} -DBUILD_TESTING=OFF \
    && rm -rf build log

FROM ${DEBIAN}-slim AS runtime
ENV DEBIAN_FRONTEND=noninteractive
COPY docker/runtime-packages.txt /tmp/runtime-packages.txt
RUN apt-get update \
    && apt-get install -y --no-install-recommends $(sed 's/#.*//' /tmp/runtime-packages.txt) \
    && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt
COPY --from=build /dvpf/install /dvpf/install
COPY launch /dvpf/launch
COPY docker/entrypoint.sh /dvpf/entrypoint.sh
WORKDIR /dvpf
ENTRYPOINT ["/dvpf/entrypoint.sh"]

# The drone: vehicle link, perception, belief tracker, planner (launch/drone.yaml). Mount the
# deployment file at /etc/dvpf/deployment.yaml; DVPF_HOST names this host in it.
FROM runtime AS drone
ENV DVPF_ROLE=drone DVPF_HOST=drone
CMD ["launch/drone.yaml"]

# The ground station: learner service (launch/ground_station.yaml).
FROM runtime AS ground_station
ENV DVPF_ROLE=ground_station DVPF_HOST=ground
CMD ["launch/ground_station.yaml"]
