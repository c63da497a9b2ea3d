<?xml version="1.0"?>
<package format="3">
  <name>dvpf_transport_fastdds</name>
  <version>0.1.0</version>
  <description>Fast DDS backend of dvpf_transport.</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>fastddsdds</depend>
  <depend>dvpf_idl</depend>
  <depend>dvpf_transport</depend>
  <export><build_type>cmake</build_type></export>
</package>
