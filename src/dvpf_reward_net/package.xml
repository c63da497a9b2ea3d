<?xml version="1.0"?>
<package format="3">
  <name>dvpf_reward_net</name>
  <version>0.1.0</version>
  <description>Paper Table 3: a fully convolutional 3D reward network (LibTorch) on OctoMap ColorOcTree features of RGB point clouds, trained by QMDP-RCNN inverse RL over many worlds; goal-directed evaluation against the tabular vanilla QMDP-RCNN and a hand-written reward.</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>dvpf_cmake</depend>
  <depend>dvpf_core</depend>
  <depend>dvpf_io</depend>
  <depend>dvpf_sim</depend>
  <depend>libtorch-dev</depend>
  <depend>liboctomap-dev</depend>
  <depend>libpcl-dev</depend>
  <test_depend>libgtest-dev</test_depend>
  <test_depend>libbenchmark-dev</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
