<?xml version="1.0"?>
<package format="3">
  <name>dvpf_transport_dds</name>
  <version>0.1.0</version>
  <description>Run-time DDS vendor factory for dvpf_transport (links the Cyclone DDS and Fast DDS backends), transport benchmark.</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>cyclonedds</depend>
  <depend>dvpf_transport_cyclone</depend>
  <depend>dvpf_transport_fastdds</depend>
  <depend>dvpf_transport</depend>
  <export><build_type>cmake</build_type></export>
</package>
