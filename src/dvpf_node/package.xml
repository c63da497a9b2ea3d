<?xml version="1.0"?>
<package format="3">
  <name>dvpf_node</name>
  <version>0.1.0</version>
  <description>What every DVPF node executable shares: the common command line, YAML parameters with key-path errors, common parameters (name, frame, heartbeat, DDS vendor and domain), the heartbeat publisher and the stop loop.</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>dvpf_io</depend>
  <depend>dvpf_transport</depend>
  <depend>yaml-cpp</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
