#include "dvpf/io/section_file.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "dvpf/io/io_error.hpp"

namespace dvpf::io {
namespace {

constexpr std::array<std::uint32_t, 1> kV1 = {1};

std::string sample_bytes() {
  SectionFileWriter w("DVPF-TEST", 1);
  const std::array<double, 6> a = {1.5, -2.0, 0.0, 1e-300, 3.25, -7.0};
  const std::array<float, 3> f = {1.0f, 2.5f, -0.125f};
  const std::array<std::int64_t, 2> i = {-5, 1LL << 40};
  w.add_f64("matrix", {2, 3}, a);
  w.add_f32("floats", {3}, f);
  w.add_i64("ints", {2}, i);
  return w.bytes();
}

// Parses and checks the schema of sample_bytes(); returns the error or "".
std::string error_of(const std::string& bytes) {
  try {
    const SectionFile f = SectionFile::parse(bytes, "f.dvpf", "DVPF-TEST", kV1);
    f.require("matrix", DType::kF64, {2, 3});
    f.require("floats", DType::kF32, {3});
    f.require("ints", DType::kI64, {2});
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

// Tests that written sections read back with their dtype, dims and exact values.
TEST(SectionFileTest, RoundTripsEveryDtype) {
  const SectionFile f = SectionFile::parse(sample_bytes(), "f", "DVPF-TEST", kV1);
  EXPECT_EQ(f.version(), 1u);
  ASSERT_EQ(f.sections().size(), 3u);
  const Section& m = f.require("matrix", DType::kF64, {2, 3});
  EXPECT_EQ(m.f64[3], 1e-300);
  EXPECT_EQ(f.require("floats", DType::kF32, {3}).f32[2], -0.125f);
  EXPECT_EQ(f.require("ints", DType::kI64, {2}).i64[1], 1LL << 40);
  EXPECT_EQ(f.find("absent"), nullptr);
}

// Tests that the encoding is little-endian with the documented header.
TEST(SectionFileTest, HeaderLayoutIsAsDocumented) {
  const std::string b = sample_bytes();
  EXPECT_EQ(b.substr(0, 16), std::string("DVPF-TEST\0\0\0\0\0\0\0", 16));
  EXPECT_EQ(b.substr(16, 4), std::string("\x01\0\0\0", 4));
  EXPECT_EQ(b.substr(20, 4), std::string("\x03\0\0\0", 4));
  EXPECT_EQ(b.substr(b.size() - 8), "DVPF-END");
}

// Tests that the CRC matches the standard check value.
TEST(SectionFileTest, Crc32MatchesZlib) { EXPECT_EQ(crc32("123456789"), 0xCBF43926U); }

// Tests that wrong magic, versions, truncation at every length and bit flips are rejected.
TEST(SectionFileTest, RejectsCorruptFiles) {
  const std::string good = sample_bytes();
  EXPECT_TRUE(std::regex_search(error_of(""), std::regex("f\\.dvpf: empty file")));
  EXPECT_TRUE(std::regex_search(error_of("hello, world\n"), std::regex("truncated")));
  std::string other = good;
  other.replace(0, 9, "DVPF-POLY");
  EXPECT_TRUE(std::regex_search(
      error_of(other), std::regex("wrong magic: expected a DVPF-TEST file, found 'DVPF-POLY'$")));
  std::string text = "k,t,x,y,z\n0,0,0,0,0\n1,1,1,1,1\n";
  EXPECT_TRUE(std::regex_search(error_of(text),
                                std::regex("found 'k,t,x,y,z\\\\x0a0,0,0,'.*not a DVPF file")));
  std::string v2 = good;
  v2[16] = 2;
  EXPECT_TRUE(std::regex_search(
      error_of(v2), std::regex("unsupported DVPF-TEST version 2 \\(this build reads 1\\)")));
  for (std::size_t n = 1; n < good.size(); ++n) {
    const std::string e = error_of(good.substr(0, n));
    EXPECT_TRUE(e.find("truncated") != std::string::npos || e.find("corrupt") != std::string::npos)
        << "length " << n << ": " << e;
  }
  EXPECT_TRUE(std::regex_search(error_of(good + "x"), std::regex("1 unexpected bytes after")));
  // Flip every bit after the header: always an error (from parse or the schema check), never
  // a crash. Payload flips are caught by the CRC, header flips by sizes, names or tags.
  EXPECT_EQ(error_of(good), "");
  for (std::size_t i = 24; i < good.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      std::string bad = good;
      bad[i] = static_cast<char>(bad[i] ^ (1 << bit));
      EXPECT_NE(error_of(bad), "") << "byte " << i << " bit " << bit;
    }
  }
}

// Tests that a huge dimension in a corrupt header fails before allocating.
TEST(SectionFileTest, HugeDimsFailWithoutAllocating) {
  std::string b = sample_bytes();
  // dims[0] of the first section sits after magic(16) version(4) count(4) name(16) dtype(4)
  // rank(4).
  for (int k = 0; k < 8; ++k) b[48 + static_cast<std::size_t>(k)] = '\xff';
  EXPECT_TRUE(std::regex_search(error_of(b), std::regex("exceed the \\d+ bytes left")));
}

// Tests that require() names missing sections, wrong dtypes and shapes and non-finite values.
TEST(SectionFileTest, RequireChecksSchema) {
  SectionFileWriter w("DVPF-TEST", 1);
  const std::array<double, 2> nan = {1.0, std::numeric_limits<double>::quiet_NaN()};
  w.add_f64("v", {2}, nan);
  const SectionFile f = SectionFile::parse(w.bytes(), "f.dvpf", "DVPF-TEST", kV1);
  EXPECT_THROW(
      {
        try {
          f.require("w", DType::kF64, {2});
        } catch (const IoError& e) {
          EXPECT_STREQ(e.what(), "f.dvpf: missing section 'w'");
          throw;
        }
      },
      IoError);
  const auto msg = [&](DType t, std::vector<std::uint64_t> d) {
    try {
      f.require("v", t, d);
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(msg(DType::kI64, {2}), "f.dvpf: section 'v' has dtype f64, expected i64");
  EXPECT_EQ(msg(DType::kF64, {1, 2}), "f.dvpf: section 'v' has dims [2], expected [1,2]");
  EXPECT_EQ(msg(DType::kF64, {2}), "f.dvpf: section 'v' holds a non-finite value at index 1");
}

// Tests that the writer rejects bad names, duplicates and size mismatches.
TEST(SectionFileTest, WriterRejectsMisuse) {
  EXPECT_THROW(SectionFileWriter("", 1), std::invalid_argument);
  EXPECT_THROW(SectionFileWriter("A-MAGIC-THAT-IS-TOO-LONG", 1), std::invalid_argument);
  SectionFileWriter w("DVPF-TEST", 1);
  const std::array<double, 2> v = {1, 2};
  EXPECT_THROW(w.add_f64("v", {3}, v), std::invalid_argument);
  EXPECT_THROW(w.add_f64("", {2}, v), std::invalid_argument);
  EXPECT_THROW(w.add_f64("a-very-long-section-name", {2}, v), std::invalid_argument);
  EXPECT_THROW(w.add_f64("v", {1, 1, 1, 1, 2}, v), std::invalid_argument);
  w.add_f64("v", {2}, v);
  EXPECT_THROW(w.add_f64("v", {2}, v), std::invalid_argument);
}

}  // namespace
}  // namespace dvpf::io
