<?xml version="1.0"?>
<package format="3">
  <name>dvpf_testing</name>
  <version>0.1.0</version>
  <description>Test support shared by the DVPF packages' tests (header-only): temporary folders, error assertions, small lattices, synthetic demonstrations, message generators.</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>dvpf_cmake</depend>
  <depend>gtest</depend>
  <export><build_type>cmake</build_type></export>
</package>
