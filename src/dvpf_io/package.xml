<?xml version="1.0"?>
<package format="3">
  <name>dvpf_io</name>
  <version>0.1.0</version>
  <description>DVPF file I/O (demonstration CSV, YAML config, model files) and small shared CLI utilities (logging, arguments, signals, JSON).</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>dvpf_core</depend>
  <depend>yaml-cpp</depend>
  <depend>nlohmann-json-dev</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
