<?xml version="1.0"?>
<package format="3">
  <name>dvpf_bag</name>
  <version>0.1.0</version>
  <description>dvpf_bag: record, info, play, reindex and export of DVPF DDS traffic (either vendor) in rosbag2's sqlite3 bag layout, like ros2 bag.</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>dvpf_cmake</depend>
  <depend>dvpf_transport</depend>
  <depend>dvpf_transport_dds</depend>
  <depend>dvpf_io</depend>
  <depend>dvpf_node</depend>
  <depend>dvpf_idl</depend>
  <depend>yaml-cpp</depend>
  <depend>libsqlite3-dev</depend>
  <test_depend>gtest</test_depend>
  <test_depend>python3</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
