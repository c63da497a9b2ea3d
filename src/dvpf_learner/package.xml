<?xml version="1.0"?>
<package format="3">
  <name>dvpf_learner</name>
  <version>0.1.0</version>
  <description>dvpf_learn: learns DVPF transition dynamics (and later rewards) from demonstrations.</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>dvpf_core</depend>
  <depend>dvpf_io</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
