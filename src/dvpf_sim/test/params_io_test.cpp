// Tests of YAML parameter files.
#include "dvpf/sim/params_io.hpp"

#include <gtest/gtest.h>

#include "dvpf/sim/error.hpp"

namespace dvpf::sim {
namespace {

// Tests that present keys override and absent keys keep their defaults.
TEST(ParamsIoTest, AppliesPresentKeys) {
  DatasetOptions o;
  apply_params_yaml(
      "vehicle: {mass_kg: 1.2}\ncontroller: {max_tilt_rad: 0.4}\n"
      "dataset: {goal_demos: 5, control_noise_std_mps: 0.1}\n",
      "p.yaml", o);
  EXPECT_EQ(o.vehicle.mass_kg, 1.2);
  EXPECT_EQ(o.controller.max_tilt_rad, 0.4);
  EXPECT_EQ(o.goal_demos, 5);
  EXPECT_EQ(o.control_noise_std_mps, 0.1);
  EXPECT_EQ(o.circle_flights, 10);
}

// Tests that typos, non-numbers and invalid values name the file and field, leaving the
// options untouched.
TEST(ParamsIoTest, RejectsBadFiles) {
  struct Case {
    const char* text;
    const char* needle;
  };
  const Case cases[] = {
      {"vehicle: {mass: 1}\n", "p.yaml: field 'vehicle.mass': unknown key"},
      {"vehicle: {mass_kg: heavy}\n", "p.yaml: field 'vehicle.mass_kg': expected a number"},
      {"dataset: {goal_demos: 2.5}\n", "p.yaml: field 'dataset.goal_demos': expected an integer"},
      {"camera: {}\n", "p.yaml: field 'camera': unknown key"},
      {"vehicle: {mass_kg: -1}\n", "p.yaml: QuadrotorParams: mass_kg"},
      {"vehicle: [1\n", "p.yaml: YAML syntax error"},
  };
  for (const auto& c : cases) {
    DatasetOptions o;
    try {
      apply_params_yaml(c.text, "p.yaml", o);
      ADD_FAILURE() << "no throw: " << c.text;
    } catch (const FileFormatError& e) {
      EXPECT_NE(std::string(e.what()).find(c.needle), std::string::npos) << e.what();
    }
    EXPECT_EQ(o.vehicle.mass_kg, QuadrotorParams{}.mass_kg);
  }
}

}  // namespace
}  // namespace dvpf::sim
