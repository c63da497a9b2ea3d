<?xml version="1.0"?>
<package format="3">
  <name>dvpf_estimator</name>
  <version>0.1.0</version>
  <description>DVPF estimation nodes: dvpf_perception (point cloud to voxel grid on the planning lattice) and dvpf_belief_tracker (BP filter over DDS), with their pure logic libraries.</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>dvpf_core</depend>
  <depend>dvpf_io</depend>
  <depend>dvpf_transport</depend>
  <depend>dvpf_transport_dds</depend>
  <depend>dvpf_node</depend>
  <depend>dvpf_msg_codec</depend>
  <depend>yaml-cpp</depend>
  <depend>libpcl-dev</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
