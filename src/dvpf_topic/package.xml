<?xml version="1.0"?>
<package format="3">
  <name>dvpf_topic</name>
  <version>0.1.0</version>
  <description>dvpf_topic: list, echo, hz, bw, info and pub on the DVPF DDS domain (Cyclone DDS or Fast DDS), like ros2 topic.</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>dvpf_transport</depend>
  <depend>dvpf_transport_dds</depend>
  <depend>dvpf_io</depend>
  <depend>dvpf_node</depend>
  <depend>yaml-cpp</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
