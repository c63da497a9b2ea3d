<?xml version="1.0"?>
<package format="3">
  <name>dvpf_latency</name>
  <version>0.1.0</version>
  <description>dvpf_command_latency: pose to velocity-command latency of a running vehicle link, belief tracker and planner over DDS, with its pure bookkeeping library.</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>dvpf_cmake</depend>
  <depend>dvpf_io</depend>
  <depend>dvpf_node</depend>
  <depend>dvpf_transport</depend>
  <depend>dvpf_transport_dds</depend>
  <test_depend>gtest</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
