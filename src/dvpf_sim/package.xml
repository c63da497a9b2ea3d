<?xml version="1.0"?>
<package format="3">
  <name>dvpf_sim</name>
  <version>0.1.0</version>
  <description>Quadrotor simulator, worlds, simulated RGB-D camera and expert demonstrations for DVPF.</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>dvpf_core</depend>
  <depend>dvpf_io</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>libpcl-all-dev</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
