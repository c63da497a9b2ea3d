cmake_minimum_required(VERSION 3.22)
project(dvpf_transport_dds VERSION 0.1.0 LANGUAGES CXX)
find_package(dvpf_cmake REQUIRED)

# The run-time vendor factory: links both DDS backends (and the in-process transport) and
# gives nodes dvpf::transport::make_participant(). Also the dvpf_transport_bench executable.
dvpf_find_package(dvpf_transport)
dvpf_find_package(dvpf_transport_cyclone)
dvpf_find_package(dvpf_transport_fastdds)

dvpf_add_library(dvpf_transport_dds SOURCES src/factory.cpp
  PUBLIC dvpf_transport::dvpf_transport
  PRIVATE dvpf_transport_cyclone::dvpf_transport_cyclone
          dvpf_transport_fastdds::dvpf_transport_fastdds)

dvpf_add_executable(dvpf_transport_bench SOURCES src/bench.cpp LIBS dvpf_transport_dds)

dvpf_package()
