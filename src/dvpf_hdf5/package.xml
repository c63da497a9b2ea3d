<?xml version="1.0"?>
<package format="3">
  <name>dvpf_hdf5</name>
  <version>0.1.0</version>
  <description>HDF5 export of DVPF models (transition kernels, R, Q, V, speed model, lattice) for use outside DVPF (Python: h5py).</description>
  <maintainer email="dvpf@example.com">DVPF</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>dvpf_cmake</depend>
  <depend>dvpf_io</depend>
  <depend>libhdf5-dev</depend>
  <test_depend>python3-h5py</test_depend>
  <export><build_type>cmake</build_type></export>
</package>
