<?xml version="1.0"?>
<package format="3">
  <name>dvpf_msg_codec</name>
  <version>0.1.0</version>
  <description>Conversions between the DVPF messages (dvpf::msg) and the core types (dvpf::core): lattice, pose, command, transition model, belief, odometry estimate, and the PolicyField layout.</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>dvpf_cmake</depend>
  <depend>dvpf_core</depend>
  <depend>dvpf_transport</depend>
  <test_depend>gtest</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
