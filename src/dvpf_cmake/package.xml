<?xml version="1.0"?>
<package format="3">
  <name>dvpf_cmake</name>
  <version>0.1.0</version>
  <description>The DVPF build idiom: project flags, dvpf_find_package / dvpf_add_library / dvpf_add_executable / dvpf_add_gtest / dvpf_package.</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <export><build_type>cmake</build_type></export>
</package>
