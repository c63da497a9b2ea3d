<?xml version="1.0"?>
<package format="3">
  <name>dvpf_transport</name>
  <version>0.1.0</version>
  <description>Vendor-neutral DVPF transport: messages, validation, pub/sub and request/reply interfaces, in-process transport.</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <export><build_type>cmake</build_type></export>
</package>
