<?xml version="1.0"?>
<package format="3">
  <name>dvpf_integration_tests</name>
  <version>0.1.0</version>
  <description>DVPF integration tests (cross-vendor DDS exchange; closed loop later).</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>cyclonedds</depend>
  <depend>dvpf_transport_dds</depend>
  <depend>dvpf_transport</depend>
  <export><build_type>cmake</build_type></export>
</package>
