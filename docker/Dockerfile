# DVPF on Debian 12: builds the workspace with the same script the README uses.
#   docker build -f docker/Dockerfile -t dvpf .
#   docker run --rm --net=host dvpf ./dvpf demo
FROM debian:12
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /dvpf
COPY . /dvpf
RUN ./dvpf deps && ./dvpf build && rm -rf log
CMD ["./dvpf", "demo"]
