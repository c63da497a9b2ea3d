<?xml version="1.0"?>
<package format="3">
  <name>dvpf_vehicle_link</name>
  <version>0.1.0</version>
  <description>DVPF vehicle link: command watchdog / failsafe, vehicle backend interface with the simulator backend, and the dvpf_vehicle_link node (pose, status, heartbeat, camera clouds over DDS).</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>dvpf_transport</depend>
  <depend>dvpf_sim</depend>
  <depend>dvpf_io</depend>
  <depend>dvpf_node</depend>
  <depend>yaml-cpp</depend>
  <depend>dvpf_transport_dds</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
