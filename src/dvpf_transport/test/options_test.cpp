#include "dvpf/transport/options.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <stdexcept>

namespace dvpf::transport {
namespace {

class OptionsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    unsetenv("DVPF_DDS");
    unsetenv("DVPF_DOMAIN_ID");
  }
  void TearDown() override { SetUp(); }
};

// Tests that Cyclone DDS on domain 0 is the default.
TEST_F(OptionsTest, DefaultsToCycloneDomainZero) {
  const char* argv[] = {"node"};
  auto o = participant_options_from(1, argv);
  EXPECT_EQ(o.vendor, Vendor::kCycloneDds);
  EXPECT_EQ(o.domain_id, 0);
}

// Tests both spellings of the command-line options and that they win over the environment.
TEST_F(OptionsTest, CommandLineOverridesEnvironment) {
  setenv("DVPF_DDS", "cyclonedds", 1);
  setenv("DVPF_DOMAIN_ID", "3", 1);
  const char* argv1[] = {"node", "--dds", "fastdds", "--other", "--domain-id=7"};
  auto o = participant_options_from(5, argv1);
  EXPECT_EQ(o.vendor, Vendor::kFastDds);
  EXPECT_EQ(o.domain_id, 7);
  const char* argv2[] = {"node", "--dds=inprocess", "--domain-id", "9"};
  o = participant_options_from(4, argv2);
  EXPECT_EQ(o.vendor, Vendor::kInProcess);
  EXPECT_EQ(o.domain_id, 9);
}

// Tests that the environment is read when there are no options.
TEST_F(OptionsTest, ReadsEnvironment) {
  setenv("DVPF_DDS", "fastdds", 1);
  setenv("DVPF_DOMAIN_ID", "12", 1);
  const char* argv[] = {"node"};
  auto o = participant_options_from(1, argv);
  EXPECT_EQ(o.vendor, Vendor::kFastDds);
  EXPECT_EQ(o.domain_id, 12);
}

// Tests that bad values are rejected with a message naming them.
TEST_F(OptionsTest, BadValuesThrow) {
  const char* v[] = {"node", "--dds", "opensplice"};
  EXPECT_THROW(participant_options_from(3, v), std::invalid_argument);
  const char* d[] = {"node", "--domain-id", "300"};
  EXPECT_THROW(participant_options_from(3, d), std::invalid_argument);
  const char* n[] = {"node", "--domain-id=x"};
  EXPECT_THROW(participant_options_from(2, n), std::invalid_argument);
  const char* m[] = {"node", "--dds"};
  EXPECT_THROW(participant_options_from(2, m), std::invalid_argument);
  try {
    parse_vendor("zenoh");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("zenoh"), std::string::npos);
  }
  EXPECT_STREQ(to_string(parse_vendor("cyclone")), "cyclonedds");
}

}  // namespace
}  // namespace dvpf::transport
