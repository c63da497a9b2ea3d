// Tests of world YAML files: round trip, fixed format, clear errors for malformed files.
#include "dvpf/sim/world_io.hpp"

#include <filesystem>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "dvpf/sim/error.hpp"
#include "dvpf/sim/world_generator.hpp"
#include "dvpf/testing/temp_dir.hpp"

namespace dvpf::sim {
namespace {

// Tests that save -> load -> save gives the same bytes and the same geometry.
TEST(WorldIoTest, RoundTripIsExact) {
  World w = generate_world(WorldGeneratorParams{}, 11);
  Fan f;
  f.p_W_m = Eigen::Vector3d(-3.0, 0.5, 1.0);
  w.fans.push_back(f);
  const std::string text = world_to_yaml(w);
  const World back = world_from_yaml(text, "mem.yaml");
  EXPECT_EQ(world_to_yaml(back), text);
  ASSERT_EQ(back.cylinders.size(), w.cylinders.size());
  ASSERT_EQ(back.fans.size(), 1u);
  ASSERT_TRUE(back.goal.has_value());
  EXPECT_NEAR((back.goal->center_m - w.goal->center_m).norm(), 0.0, 1e-6);
  EXPECT_EQ(back.cylinders[0].color, w.cylinders[0].color);

  const dvpf::testing::TempDir tmp("dvpf_sim_world_io_test");
  const auto path = tmp / "world.yaml";
  save_world(w, path);
  EXPECT_EQ(world_to_yaml(load_world(path)), text);
}

// Tests that malformed files are rejected with the file name and the offending field.
TEST(WorldIoTest, MalformedFilesNameFileAndField) {
  const std::string arena = "arena: {min_m: [-2.5, -2.5, 0], max_m: [2.5, 2.5, 2]}\n";
  struct Case {
    std::string text;
    std::string pattern;
  };
  const Case cases[] = {
      {"", "bad.yaml: empty world file"},
      {"arena: [1, 2\n", "bad.yaml: YAML syntax error at line"},
      {"name: x\n", "bad.yaml: field 'arena': missing"},
      {"arena: {min_m: [0, 0], max_m: [1, 1, 1]}\n",
       "bad.yaml: field 'arena.min_m': expected a list of 3"},
      {arena + "cylinders:\n  - {center_xy_m: [0, 0], radius_m: abc}\n",
       "bad.yaml: field 'cylinders\\[0\\].radius_m': expected a number, got 'abc'"},
      {arena + "cylinders:\n  - {center_xy_m: [0, 0], radius_m: 0.2}\n  - {center_xy_m: [1, 1], "
               "radius_m: -1}\n",
       "bad.yaml: .*cylinders\\[1\\].radius_m"},
      {arena + "cuboids:\n  - {center_m: [0, 0, 1], half_extent_m: [1, 1, 1], colour: [1, 2, 3]}\n",
       "bad.yaml: field 'cuboids\\[0\\].colour': unknown key"},
      {arena + "goal: {center_m: [0, 0, .nan], radius_m: 0.1}\n",
       "bad.yaml: field 'goal.center_m\\[2\\]': expected a finite number"},
      {arena + "goal: {center_m: [0, 0, 1], radius_m: 0.1, color: [300, 0, 0]}\n",
       "bad.yaml: field 'goal.color\\[0\\]': expected an integer in \\[0, 255\\]"},
      {arena + "fans:\n  - {position_m: [0, 0, 1], direction: [0, 0, 0], speed_mps: 3}\n",
       "bad.yaml: .*fans\\[0\\].*direction"},
      {arena + "cylinders: 3\n", "bad.yaml: field 'cylinders': expected a list"},
      {arena + "obstacles: []\n", "bad.yaml: field 'obstacles': unknown key"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    try {
      world_from_yaml(c.text, "bad.yaml");
      ADD_FAILURE() << "no throw";
    } catch (const FileFormatError& e) {
      EXPECT_TRUE(std::regex_search(e.what(), std::regex(c.pattern))) << e.what();
    }
  }
}

// Tests that a missing file is reported with its path.
TEST(WorldIoTest, MissingFileNamesPath) {
  try {
    load_world("/nonexistent/world.yaml");
    FAIL();
  } catch (const FileFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/world.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace dvpf::sim
