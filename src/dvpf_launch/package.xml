<?xml version="1.0"?>
<package format="3">
  <name>dvpf_launch</name>
  <version>0.1.0</version>
  <description>dvpf_launch: starts the nodes of a YAML launch file, prefixes their output, stops them all on Ctrl-C, fails fast when one dies, respawns on request.</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>dvpf_io</depend>
  <depend>yaml-cpp</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
