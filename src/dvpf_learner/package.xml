<?xml version="1.0"?>
<package format="3">
  <name>dvpf_learner</name>
  <version>0.1.0</version>
  <description>dvpf_learn: learns DVPF transition dynamics and rewards from demonstrations, evaluates policies (paper Tables 1 and 2); dvpf_learner_service serves the same jobs over DDS.</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>dvpf_core</depend>
  <depend>dvpf_io</depend>
  <depend>dvpf_transport</depend>
  <depend>dvpf_transport_dds</depend>
  <depend>dvpf_node</depend>
  <depend>dvpf_msg_codec</depend>
  <depend>dvpf_hdf5</depend>
  <depend>dvpf_bag</depend>
  <test_depend>dvpf_sim</test_depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
