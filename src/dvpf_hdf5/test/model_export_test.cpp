#include "dvpf/hdf5/model_export.hpp"

#include <hdf5.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/io/io_error.hpp"
#include "dvpf/io/model_file.hpp"
#include "dvpf/io/policy_file.hpp"
#include "dvpf/testing/temp_dir.hpp"

namespace dvpf::hdf5 {
namespace {

namespace fs = std::filesystem;

// The version-1 fixtures of dvpf_io (installed with its sources; found from this source tree).
const fs::path kFixtures = fs::path(DVPF_READ_SCRIPT).parent_path() / "../../dvpf_io/test/fixtures";

class ModelExportTest : public ::testing::Test {
 protected:
  // Runs the Python reader (h5py, no DVPF code) on `file`; returns its exit status.
  static int read_with_python(const fs::path& file, const std::string& kind,
                              const std::string& extra = "") {
    const std::string cmd = std::string(DVPF_PYTHON) + " " + DVPF_READ_SCRIPT + " " +
                            file.string() + " " + kind + " " + extra;
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  // Reads a float dataset with the HDF5 C API; returns its values and fills `dims`.
  static std::vector<float> read_floats(const fs::path& file, const std::string& name,
                                        std::vector<hsize_t>& dims) {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    EXPECT_GE(f, 0);
    const hid_t ds = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
    const hid_t space = H5Dget_space(ds);
    const int rank = H5Sget_simple_extent_ndims(space);
    dims.assign(static_cast<std::size_t>(rank), 0);
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    std::size_t n = 1;
    for (const hsize_t d : dims) n *= static_cast<std::size_t>(d);
    std::vector<float> out(n);
    H5Dread(ds, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
    H5Sclose(space);
    H5Dclose(ds);
    H5Fclose(f);
    return out;
  }

  dvpf::testing::TempDir tmp_{"dvpf_hdf5_test"};
  const fs::path dir_ = tmp_.path();
};

// Tests that a policy's Q is stored as [action, yaw, z, y, x] with x innermost: element
// (a, s) of the core's action-major table lands at Q[a][iyaw][iz][iy][ix] for s's coordinates.
TEST_F(ModelExportTest, PolicyTablesKeepTheLatticeLayout) {
  io::PolicyBundle b = io::load_policy(kFixtures / "policy_v1.dvpf");
  const core::Lattice lattice(b.dynamics.lattice);
  const std::size_t n = lattice.size();
  for (std::size_t a = 0; a < 8; ++a) {
    for (std::size_t s = 0; s < n; ++s) b.dvpf.q[a * n + s] = static_cast<float>(a * 1000 + s);
  }
  const fs::path out = dir_ / "probe.h5";
  export_policy(b, out, "probe");
  std::vector<hsize_t> dims;
  const std::vector<float> q = read_floats(out, "/dvpf/Q", dims);
  ASSERT_EQ(dims, (std::vector<hsize_t>{
                      8, static_cast<hsize_t>(lattice.nyaw()), static_cast<hsize_t>(lattice.nz()),
                      static_cast<hsize_t>(lattice.ny()), static_cast<hsize_t>(lattice.nx())}));
  const std::size_t s = lattice.index({3, 1, 1, 2});
  const std::size_t at = ((((5 * dims[1] + 2) * dims[2] + 1) * dims[3] + 1) * dims[4] + 3);
  EXPECT_EQ(q[at], static_cast<float>(5 * 1000 + s));
  EXPECT_EQ(read_with_python(out, "policy", "--layout-probe"), 0);
}

// Tests that the policy fixture exports and that a reader with only h5py finds every dataset
// with its units, shapes that agree with the lattice and kernels that sum to 1.
TEST_F(ModelExportTest, PolicyFixtureReadsInPython) {
  const fs::path out = dir_ / "policy.h5";
  EXPECT_EQ(export_model_file(kFixtures / "policy_v1.dvpf", out), "policy");
  EXPECT_FALSE(fs::exists(dir_ / "policy.h5.tmp"));
  EXPECT_EQ(read_with_python(out, "policy"), 0);
}

// Tests that a transition model exports with its kernels, logits and lattice.
TEST_F(ModelExportTest, TransitionFixtureReadsInPython) {
  const fs::path out = dir_ / "transition.h5";
  EXPECT_EQ(export_model_file(kFixtures / "transition_v1.dvpf", out), "transition");
  EXPECT_EQ(read_with_python(out, "transition"), 0);
}

// Tests that the Python reader fails on a file that is not a DVPF export (the check can fail).
TEST_F(ModelExportTest, PythonReaderRejectsAnotherKind) {
  const fs::path out = dir_ / "transition.h5";
  export_model_file(kFixtures / "transition_v1.dvpf", out);
  EXPECT_NE(read_with_python(out, "policy"), 0);
}

// Tests that an input that is no model file is refused with its path named.
TEST_F(ModelExportTest, UnknownInputIsNamed) {
  const fs::path in = dir_ / "notes.txt";
  {
    std::FILE* f = std::fopen(in.c_str(), "w");
    std::fputs("hello", f);
    std::fclose(f);
  }
  try {
    export_model_file(in, dir_ / "out.h5");
    FAIL() << "no error";
  } catch (const io::IoError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex("notes\\.txt.*unknown magic"))) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "out.h5"));
}

// Tests that an output folder that does not exist is an error naming the output file, and no
// temporary file is left behind.
TEST_F(ModelExportTest, UnwritableOutputIsNamed) {
  const fs::path out = dir_ / "missing" / "out.h5";
  try {
    export_model_file(kFixtures / "transition_v1.dvpf", out);
    FAIL() << "no error";
  } catch (const io::IoError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex("missing/out\\.h5\\.tmp.*cannot create")))
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "missing"));
}

}  // namespace
}  // namespace dvpf::hdf5
