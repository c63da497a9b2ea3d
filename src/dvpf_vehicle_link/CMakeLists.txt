cmake_minimum_required(VERSION 3.22)
project(dvpf_vehicle_link VERSION 0.1.0 LANGUAGES CXX)
find_package(dvpf_cmake REQUIRED)

# The vehicle link: command watchdog (pure logic), the vehicle backend interface with the
# simulator backend, the node (transport) and its executable. Its integration tests over DDS
# live in the workspace's test/ package.
dvpf_find_package(Threads)
dvpf_find_package(dvpf_core)   # durations (seconds -> nanoseconds)
dvpf_find_package(dvpf_transport)
dvpf_find_package(dvpf_sim)
dvpf_find_package(dvpf_io)
dvpf_find_package(dvpf_node)
dvpf_find_package(yaml-cpp)
# The run-time vendor factory (Cyclone DDS, Fast DDS, in-process).
dvpf_find_package(dvpf_transport_dds)

# Pure logic: the command watchdog / failsafe, the geofence, the operator gate, the status
# mode, the heartbeat health, the real-time pacing and the latency histogram. No middleware,
# no clock (time is an argument; the gate and the mode use the message enums of
# dvpf_transport's headers).
dvpf_add_library(dvpf_vehicle_link_logic EXPORT_NAME logic
  SOURCES src/command_watchdog.cpp src/geofence.cpp src/operator_gate.cpp src/status_mode.cpp
          src/heartbeat_health.cpp src/realtime_pacer.cpp src/latency_histogram.cpp
  PUBLIC dvpf_transport::dvpf_transport PRIVATE dvpf_core::dvpf_core)

# Vehicle backend interface + simulator backend. No middleware.
dvpf_add_library(dvpf_vehicle_link_backend EXPORT_NAME backend SOURCES src/sim_backend.cpp
  PUBLIC dvpf_vehicle_link_logic dvpf_sim::dvpf_sim)

# The node: params, transport, watchdog and backend together.
dvpf_add_library(dvpf_vehicle_link_node EXPORT_NAME node
  SOURCES src/params.cpp src/vehicle_link_node.cpp
  PUBLIC dvpf_vehicle_link_backend dvpf_node::dvpf_node dvpf_transport::dvpf_transport
         Threads::Threads
  PRIVATE dvpf_io::dvpf_io yaml-cpp)

dvpf_add_executable(dvpf_vehicle_link SOURCES src/main.cpp DT_RPATH
  LIBS dvpf_vehicle_link_node dvpf_io::dvpf_io dvpf_transport_dds::dvpf_transport_dds)
# The operator's client (arm, takeoff, land, hold, resume, estop, disarm).
dvpf_add_executable(dvpf_operator SOURCES src/operator_main.cpp DT_RPATH
  LIBS dvpf_node::dvpf_node dvpf_transport_dds::dvpf_transport_dds)

include(CTest)
if(BUILD_TESTING)
  dvpf_add_gtest(dvpf_vehicle_link_watchdog_test
    SOURCES test/command_watchdog_test.cpp test/geofence_test.cpp test/operator_gate_test.cpp
            test/status_mode_test.cpp test/heartbeat_health_test.cpp test/realtime_pacer_test.cpp
            test/latency_histogram_test.cpp
    LIBS dvpf_vehicle_link_logic)
  dvpf_add_gtest(dvpf_vehicle_link_backend_test SOURCES test/sim_backend_test.cpp
    LIBS dvpf_vehicle_link_backend)
  dvpf_add_gtest(dvpf_vehicle_link_node_test
    SOURCES test/params_test.cpp test/vehicle_link_node_test.cpp
    LIBS dvpf_vehicle_link_node)
  target_compile_definitions(dvpf_vehicle_link_node_test PRIVATE
    DVPF_VEHICLE_LINK_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  add_test(NAME dvpf_vehicle_link_help COMMAND dvpf_vehicle_link --help)
  add_test(NAME dvpf_operator_help COMMAND dvpf_operator --help)
  add_test(NAME dvpf_operator_bad_command COMMAND dvpf_operator --command fly)
  set_tests_properties(dvpf_operator_bad_command PROPERTIES
    PASS_REGULAR_EXPRESSION "--command: 'fly': must be hold, resume")
  add_test(NAME dvpf_vehicle_link_default_params
    COMMAND dvpf_vehicle_link --params ${CMAKE_CURRENT_SOURCE_DIR}/config/vehicle_link.yaml
            --print-params)
  # The deployment's geofence reaches the vehicle link through DVPF_GEOFENCE (dvpf_launch sets
  # it); a malformed value is refused naming the variable.
  add_test(NAME dvpf_vehicle_link_geofence_from_env COMMAND dvpf_vehicle_link --print-params)
  set_tests_properties(dvpf_vehicle_link_geofence_from_env PROPERTIES
    ENVIRONMENT "DVPF_GEOFENCE=-1,-1.5,0,1,1.5,1.25"
    PASS_REGULAR_EXPRESSION "geofence: \\{enabled: true, min_m: \\[-1, -1.5, 0\\], max_m: \\[1, 1.5, 1.25\\]")
  add_test(NAME dvpf_vehicle_link_geofence_env_refused COMMAND dvpf_vehicle_link --print-params)
  set_tests_properties(dvpf_vehicle_link_geofence_env_refused PROPERTIES
    ENVIRONMENT "DVPF_GEOFENCE=1,2,3"
    PASS_REGULAR_EXPRESSION "DVPF_GEOFENCE: '1,2,3': expected six finite numbers")
endif()

dvpf_package()
