<?xml version="1.0"?>
<package format="3">
  <name>dvpf_bench</name>
  <version>0.1.0</version>
  <description>Side-by-side benchmark: dvpf_core's VI sweep, dense prediction, dense and sparse belief steps and IRL epoch beside LibTorch peers that compute the same thing (checked), in one process on the same thread count (dvpf_bench, ./dvpf bench).</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>dvpf_cmake</depend>
  <depend>dvpf_core</depend>
  <depend>dvpf_io</depend>
  <depend>libtorch-dev</depend>
  <test_depend>libgtest-dev</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
