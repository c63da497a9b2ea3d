<?xml version="1.0"?>
<package format="3">
  <name>dvpf_planner</name>
  <version>0.1.0</version>
  <description>DVPF planner node: latched policy field + belief (or pose) to velocity commands in dvpf, vanilla or expert (circle, demonstration recording) mode; policy field codec; pose-to-command latency probe.</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>dvpf_core</depend>
  <depend>dvpf_io</depend>
  <depend>dvpf_sim</depend>
  <depend>dvpf_transport</depend>
  <depend>dvpf_transport_dds</depend>
  <depend>dvpf_msg_codec</depend>
  <depend>dvpf_node</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
