cmake_minimum_required(VERSION 3.22)
project(dvpf_hdf5 VERSION 0.1.0 LANGUAGES C CXX)
find_package(dvpf_cmake REQUIRED)

# Models a researcher can open without this repository: DVPF-TRANSITION and DVPF-POLICY as
# HDF5 (named, shaped datasets with units), read back from Python with h5py.
dvpf_find_package(dvpf_io)
dvpf_find_package(HDF5 COMPONENTS C PRIVATE)   # behind the shared library only

dvpf_add_library(dvpf_hdf5 SOURCES src/model_export.cpp
  PUBLIC dvpf_io::dvpf_io PRIVATE HDF5::HDF5)

include(CTest)
if(BUILD_TESTING)
  find_package(dvpf_testing REQUIRED)
  dvpf_add_gtest(dvpf_hdf5_test SOURCES test/model_export_test.cpp
    LIBS dvpf_hdf5 HDF5::HDF5 dvpf_testing::dvpf_testing)
  # Debian's interpreter: python3-h5py (installed by ./dvpf) lives there, not in a pyenv.
  find_program(DVPF_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
  target_compile_definitions(dvpf_hdf5_test PRIVATE
    DVPF_PYTHON="${DVPF_SYSTEM_PYTHON}" DVPF_READ_SCRIPT="${PROJECT_SOURCE_DIR}/test/read_model.py")
endif()

dvpf_package()
