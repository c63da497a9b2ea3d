#include "dvpf/hdf5/model_export.hpp"

#include <hdf5.h>

#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include "dvpf/core/lattice.hpp"
#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/io_error.hpp"
#include "dvpf/io/model_file.hpp"

namespace dvpf::hdf5 {
namespace {

// One HDF5 handle, closed by the matching H5?close on scope exit.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer close) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  Closer close_;
};

// Writes one file; every failure becomes an IoError naming the output path.
class Writer {
 public:
  explicit Writer(std::filesystem::path path) : path_(std::move(path)) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported as IoError instead
    file_ = H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file_ < 0) fail("cannot create the HDF5 file");
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  ~Writer() {
    if (file_ >= 0) H5Fclose(file_);
  }
  void close() {
    const herr_t rc = H5Fclose(file_);
    file_ = -1;
    if (rc < 0) fail("cannot finish the HDF5 file");
  }

  void group(const std::string& name) {
    Handle g(H5Gcreate2(file_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!g.ok()) fail("cannot create group " + name);
  }

  void string_attribute(const std::string& object, const std::string& name,
                        const std::string& value) {
    Handle obj(H5Oopen(file_, object.c_str(), H5P_DEFAULT), H5Oclose);
    if (!obj.ok()) fail("cannot open " + object);
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), H5T_VARIABLE);
    H5Tset_cset(type.get(), H5T_CSET_UTF8);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(
        H5Acreate2(obj.get(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
        H5Aclose);
    const char* text = value.c_str();
    if (!attr.ok() || H5Awrite(attr.get(), type.get(), &text) < 0) {
      fail("cannot write attribute " + object + "@" + name);
    }
  }

  void int_attribute(const std::string& object, const std::string& name, std::int64_t value) {
    Handle obj(H5Oopen(file_, object.c_str(), H5P_DEFAULT), H5Oclose);
    if (!obj.ok()) fail("cannot open " + object);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(
        H5Acreate2(obj.get(), name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
        H5Aclose);
    if (!attr.ok() || H5Awrite(attr.get(), H5T_NATIVE_INT64, &value) < 0) {
      fail("cannot write attribute " + object + "@" + name);
    }
  }

  template <typename T>
  void dataset(const std::string& name, std::span<const T> values, std::vector<hsize_t> dims,
               const std::string& units, const std::string& description) {
    std::size_t count = 1;
    for (const hsize_t d : dims) count *= static_cast<std::size_t>(d);
    if (count != values.size()) {
      throw std::invalid_argument(name + ": " + std::to_string(values.size()) +
                                  " values for a shape of " + std::to_string(count));
    }
    Handle space(dims.empty()
                     ? H5Screate(H5S_SCALAR)
                     : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                 H5Sclose);
    const hid_t file_type = std::is_same_v<T, float>    ? H5T_IEEE_F32LE
                            : std::is_same_v<T, double> ? H5T_IEEE_F64LE
                                                        : H5T_STD_I64LE;
    const hid_t mem_type = std::is_same_v<T, float>    ? H5T_NATIVE_FLOAT
                           : std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE
                                                       : H5T_NATIVE_INT64;
    Handle ds(H5Dcreate2(file_, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                         H5P_DEFAULT),
              H5Dclose);
    if (!ds.ok() ||
        H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
      fail("cannot write dataset " + name);
    }
    string_attribute(name, "units", units);
    string_attribute(name, "description", description);
  }

  void scalar(const std::string& name, double value, const std::string& units,
              const std::string& description) {
    dataset<double>(name, std::span<const double>(&value, 1), {}, units, description);
  }

  void strings(const std::string& name, const std::vector<std::string>& values,
               const std::string& description) {
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), H5T_VARIABLE);
    H5Tset_cset(type.get(), H5T_CSET_UTF8);
    const hsize_t n = values.size();
    Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose);
    std::vector<const char*> ptrs;
    for (const auto& v : values) ptrs.push_back(v.c_str());
    Handle ds(H5Dcreate2(file_, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT,
                         H5P_DEFAULT),
              H5Dclose);
    if (!ds.ok() ||
        H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()) < 0) {
      fail("cannot write dataset " + name);
    }
    string_attribute(name, "units", "");
    string_attribute(name, "description", description);
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw io::IoError(io::ErrorLocation(path_.string()), what);
  }

 private:
  std::filesystem::path path_;
  hid_t file_ = -1;
};

std::vector<hsize_t> cell_shape(const core::Lattice& lattice, bool per_action) {
  std::vector<hsize_t> dims;
  if (per_action) dims.push_back(core::kNumActions);
  for (const int axis : {3, 2, 1, 0}) dims.push_back(static_cast<hsize_t>(lattice.bins(axis)));
  return dims;
}

void write_lattice(Writer& w, const core::Lattice& lattice) {
  w.group("/lattice");
  static const std::array<const char*, 4> kNames = {"/lattice/x_m", "/lattice/y_m", "/lattice/z_m",
                                                    "/lattice/yaw_rad"};
  for (int axis = 0; axis < 4; ++axis) {
    std::vector<double> points(static_cast<std::size_t>(lattice.bins(axis)));
    for (int i = 0; i < lattice.bins(axis); ++i) {
      core::Coord4 c{0, 0, 0, 0};
      c[static_cast<std::size_t>(axis)] = i;
      points[static_cast<std::size_t>(i)] = lattice.point(c)[axis];
    }
    const hsize_t n = points.size();
    w.dataset<double>(kNames[static_cast<std::size_t>(axis)], points, {n}, axis == 3 ? "rad" : "m",
                      axis == 3 ? "yaw lattice points, circular" : "lattice point coordinates");
  }
  const std::vector<std::int64_t> shape = {lattice.nyaw(), lattice.nz(), lattice.ny(),
                                           lattice.nx()};
  w.dataset<std::int64_t>("/lattice/shape", shape, {4}, "cells",
                          "nyaw, nz, ny, nx: the shape of every per-cell array (x innermost)");
}

void write_transition(Writer& w, const core::DynamicsModel& model) {
  w.group("/transition");
  w.scalar("/transition/dt_s", model.dt_s, "s", "filter step");
  const std::vector<double> scale = {model.scale.vx_mps, model.scale.vy_mps, model.scale.vz_mps,
                                     model.scale.yaw_rate_radps};
  w.dataset<double>("/transition/action_scale", scale, {4}, "m/s, m/s, m/s, rad/s",
                    "nominal speed of a unit basis action: vx, vy, vz, yaw rate");
  w.strings("/transition/actions", {"+x", "-x", "+y", "-y", "+z", "-z", "+yaw", "-yaw"},
            "the basis actions, in the order of the first axis of kernels, logits, R and Q");
  std::vector<double> kernels, logits;
  for (int a = 0; a < core::kNumActions; ++a) {
    const auto& k = model.transition.kernel(a);
    const auto& l = model.transition.logits(a);
    for (int t = 0; t < static_cast<int>(k.size()); ++t) {
      kernels.push_back(k[static_cast<std::size_t>(t)]);
      logits.push_back(l[static_cast<std::size_t>(t)]);
    }
  }
  const std::vector<hsize_t> kdims = {core::kNumActions, 3, 3, 3, 3};
  w.dataset<double>("/transition/kernels", kernels, kdims, "probability",
                    "p(offset | action): axes action, dyaw, dz, dy, dx with offsets -1, 0, +1 "
                    "cells; each action's kernel sums to 1");
  w.dataset<double>("/transition/logits", logits, kdims, "",
                    "softmax logits of the kernels (same axes)");
}

void write_root(Writer& w, const std::string& kind, const std::string& source) {
  w.string_attribute("/", "format", "dvpf-model-hdf5");
  w.int_attribute("/", "format_version", kFormatVersion);
  w.string_attribute("/", "kind", kind);
  w.string_attribute("/", "source", source);
}

// Runs `write` on "<out>.tmp" and renames it over `out` (readers never see a partial file).
template <typename F>
void write_atomically(const std::filesystem::path& out, F&& write) {
  std::filesystem::path tmp = out;
  tmp += ".tmp";
  try {
    Writer w(tmp);
    write(w);
    w.close();
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, out, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw io::IoError(io::ErrorLocation(out.string()), "cannot rename the temporary file");
  }
}

}  // namespace

void export_transition(const core::DynamicsModel& model, const std::filesystem::path& out,
                       const std::string& source) {
  const core::Lattice lattice(model.lattice);
  write_atomically(out, [&](Writer& w) {
    write_root(w, "transition", source);
    write_lattice(w, lattice);
    write_transition(w, model);
  });
}

void export_policy(const io::PolicyBundle& bundle, const std::filesystem::path& out,
                   const std::string& source) {
  bundle.validate();
  const core::Lattice lattice(bundle.dynamics.lattice);
  write_atomically(out, [&](Writer& w) {
    write_root(w, "policy", source);
    write_lattice(w, lattice);
    write_transition(w, bundle.dynamics);
    w.group("/policy");
    w.scalar("/policy/gamma", bundle.gamma, "", "value-iteration discount");
    w.scalar("/policy/temperature", bundle.options.temperature, "",
             "softmax temperature of the DVPF field");
    w.scalar("/policy/min_direction_l1", bundle.options.min_direction_l1, "",
             "below this |d|_1 the DVPF field commands zero");
    w.scalar("/policy/normalise_direction", bundle.options.normalise_direction ? 1.0 : 0.0, "",
             "1: DVPF commands d / |d|_1 at the model speed");
    w.scalar("/policy/vanilla_scaled_speed", bundle.options.vanilla_scaled_speed, "",
             "scaled L1 speed of the vanilla command (<= 0: the speed model's mean)");
    w.scalar("/policy/vanilla_nearest_cell", bundle.options.vanilla_nearest_cell ? 1.0 : 0.0, "",
             "1: the vanilla belief is the nearest lattice cell");
    const core::VehicleLimits& limits = bundle.options.limits;
    w.scalar("/policy/max_speed_xy_mps", limits.max_speed_xy_mps, "m/s",
             "horizontal speed limit every command is shaped to (0: none)");
    w.scalar("/policy/max_speed_z_mps", limits.max_speed_z_mps, "m/s",
             "vertical speed limit every command is shaped to (0: none)");
    w.scalar("/policy/max_yaw_rate_radps", limits.max_yaw_rate_radps, "rad/s",
             "yaw-rate limit every command is clamped to (0: none)");
    const auto per_action = cell_shape(lattice, true);
    const auto per_cell = cell_shape(lattice, false);
    for (const auto& [name, tables] :
         {std::pair<std::string, const io::PolicyTables*>{"dvpf", &bundle.dvpf},
          std::pair<std::string, const io::PolicyTables*>{"vanilla", &bundle.vanilla}}) {
      const std::string g = "/" + name;
      w.group(g);
      w.dataset<float>(g + "/R", tables->reward, per_action, "",
                       "learned reward R(a, yaw, z, y, x)");
      w.dataset<float>(g + "/Q", tables->q, per_action, "", "Q(a, s) = R + gamma T V");
      w.dataset<float>(g + "/V", tables->value, per_cell, "", "V(s) = max_a Q(a, s)");
    }
    w.group("/speed_model");
    w.dataset<double>("/speed_model/weight", bundle.speed.weight, per_cell, "",
                      "sum of the demonstrations' memberships per cell");
    w.dataset<double>("/speed_model/weighted_speed", bundle.speed.weighted_speed, per_cell,
                      "scaled L1 speed", "membership-weighted sum of demonstrated speeds");
    w.scalar("/speed_model/global_mean", bundle.speed.global_mean, "scaled L1 speed",
             "the demonstrations' mean speed (the prior)");
    w.scalar("/speed_model/prior_weight", bundle.speed.prior_weight, "",
             "weight of the prior against the per-cell evidence");
  });
}

std::string export_model_file(const std::filesystem::path& in, const std::filesystem::path& out) {
  const std::string bytes = io::read_file(in);
  const std::string_view magic(bytes.data(), bytes.size() < 16 ? bytes.size() : 16);
  if (magic.starts_with(io::kPolicyMagic)) {
    export_policy(io::decode_policy(bytes, in.string()), out, in.string());
    return "policy";
  }
  if (magic.starts_with(io::kTransitionMagic)) {
    export_transition(io::decode_dynamics_model(bytes, in.string()), out, in.string());
    return "transition";
  }
  throw io::IoError(io::ErrorLocation(in.string()),
                    "not a DVPF-TRANSITION or DVPF-POLICY file (unknown magic)");
}

}  // namespace dvpf::hdf5
