<?xml version="1.0"?>
<package format="3">
  <name>dvpf_idl</name>
  <version>0.1.0</version>
  <description>DVPF message IDL, generated for Cyclone DDS (idlc) and Fast DDS (fastddsgen) at build time.</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>cyclonedds</depend>
  <depend>fastrtps</depend>
  <export><build_type>cmake</build_type></export>
</package>
