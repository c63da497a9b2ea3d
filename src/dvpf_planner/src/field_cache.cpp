#include "dvpf/planner/field_cache.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/io_error.hpp"
#include "dvpf/io/section_file.hpp"
#include "dvpf/msg_codec/provenance.hpp"
#include "dvpf/planner/planner.hpp"

namespace dvpf::planner {

std::string encode_field_cache(const msg::PolicyField& f) {
  io::SectionFileWriter w(std::string(kFieldCacheMagic), kFieldCacheVersion);
  const msg::LatticeSpec& l = f.lattice;
  const std::array<double, 6> bounds = {l.x_min_m, l.x_max_m, l.y_min_m,
                                        l.y_max_m, l.z_min_m, l.z_max_m};
  w.add_f64("lattice_bounds", {3, 2}, bounds);
  const std::array<std::int64_t, 4> bins = {l.x_bins, l.y_bins, l.z_bins, l.yaw_bins};
  w.add_i64("lattice_bins", {4}, bins);
  if (f.version > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    throw io::IoError({"field cache"}, "field version " + std::to_string(f.version) +
                                           " does not fit the cache's 63-bit version");
  }
  const std::array<std::int64_t, 1> version = {static_cast<std::int64_t>(f.version)};
  w.add_i64("version", {1}, version);
  const std::array<std::int64_t, 1> stamp = {f.header.stamp_ns};
  w.add_i64("stamp_ns", {1}, stamp);
  const std::array<std::int64_t, 1> vpc = {f.values_per_cell};
  w.add_i64("values_per_cell", {1}, vpc);
  w.add_f32("values", {f.values.size()}, f.values);
  const std::array<double, 7> params = {f.dt_s,
                                        f.temperature,
                                        f.speed_prior_weight,
                                        f.action_scale[0],
                                        f.action_scale[1],
                                        f.action_scale[2],
                                        f.action_scale[3]};
  w.add_f64("parameters", {7}, params);
  const std::array<double, 4> limits = {f.limits.max_speed_xy_mps, f.limits.max_speed_z_mps,
                                        f.limits.max_yaw_rate_radps, f.limits.max_accel_mps2};
  w.add_f64("limits", {4}, limits);
  const std::string text = msg_codec::provenance_to_text(f.provenance);
  std::vector<std::int64_t> chars(text.begin(), text.end());
  for (std::int64_t& c : chars) c &= 0xFF;  // bytes, whatever the sign of char
  w.add_i64("provenance", {chars.size()}, chars);
  return w.bytes();
}

msg::PolicyField decode_field_cache(std::string_view bytes, const std::string& source) {
  // Version 1 (before provenance): no limits, no provenance (the field checks judge that).
  static constexpr std::array<std::uint32_t, 2> kVersions = {1, kFieldCacheVersion};
  const io::SectionFile file = io::SectionFile::parse(bytes, source, kFieldCacheMagic, kVersions);
  msg::PolicyField f;
  const std::vector<double>& b = file.require("lattice_bounds", io::DType::kF64, {3, 2}).f64;
  const std::vector<std::int64_t>& bins = file.require("lattice_bins", io::DType::kI64, {4}).i64;
  std::uint64_t cells = 1;
  for (std::int64_t n : bins) {
    if (n < 1 || n > (std::int64_t{1} << 22)) {
      throw io::IoError({source}, "section 'lattice_bins': " + std::to_string(n) +
                                      " bins on an axis (1 .. 2^22 allowed)");
    }
    cells *= static_cast<std::uint64_t>(n);
    if (cells > kMaxFieldCells) {
      throw io::IoError({source}, "section 'lattice_bins': more than " +
                                      std::to_string(kMaxFieldCells) + " cells");
    }
  }
  f.lattice = {b[0],
               b[1],
               static_cast<std::int32_t>(bins[0]),
               b[2],
               b[3],
               static_cast<std::int32_t>(bins[1]),
               b[4],
               b[5],
               static_cast<std::int32_t>(bins[2]),
               static_cast<std::int32_t>(bins[3])};
  const std::int64_t version = file.require("version", io::DType::kI64, {1}).i64[0];
  if (version < 0) throw io::IoError({source}, "section 'version': negative");
  f.version = static_cast<std::uint64_t>(version);
  f.header.stamp_ns = file.require("stamp_ns", io::DType::kI64, {1}).i64[0];
  const std::int64_t vpc = file.require("values_per_cell", io::DType::kI64, {1}).i64[0];
  if (vpc != 8 && vpc != 10) {
    throw io::IoError({source},
                      "section 'values_per_cell': " + std::to_string(vpc) + " (8 or 10 expected)");
  }
  f.values_per_cell = static_cast<std::uint32_t>(vpc);
  f.values = file.require("values", io::DType::kF32, {cells * static_cast<std::uint64_t>(vpc)}).f32;
  const std::vector<double>& p = file.require("parameters", io::DType::kF64, {7}).f64;
  f.dt_s = p[0];
  f.temperature = p[1];
  f.speed_prior_weight = p[2];
  f.action_scale = {p[3], p[4], p[5], p[6]};
  if (file.version() < 2) return f;
  const std::vector<double>& l = file.require("limits", io::DType::kF64, {4}).f64;
  f.limits = {l[0], l[1], l[2], l[3]};
  const io::Section* prov = file.find("provenance");
  if (prov == nullptr || prov->dtype != io::DType::kI64 || prov->dims.size() != 1) {
    throw io::IoError({source}, "section 'provenance': missing or not i64 [N]");
  }
  std::string text;
  text.reserve(prov->i64.size());
  for (const std::int64_t c : prov->i64) {
    if (c < 0 || c > 255) {
      throw io::IoError({source}, "section 'provenance': " + std::to_string(c) + " is not a byte");
    }
    text.push_back(static_cast<char>(static_cast<unsigned char>(c)));
  }
  try {
    f.provenance = msg_codec::provenance_from_text(text, source);
  } catch (const msg_codec::ConversionError& e) {
    throw io::IoError({source}, e.what());
  }
  return f;
}

void save_field_cache(const std::filesystem::path& path, const msg::PolicyField& field) {
  io::write_file_atomic(path, encode_field_cache(field));
}

msg::PolicyField load_field_cache(const std::filesystem::path& path) {
  return decode_field_cache(io::read_file(path), path.string());
}

}  // namespace dvpf::planner
