// Where a demonstration comes from: what `dvpf_learn transition|reward|evaluate --demos`,
// `dvpf_learner_client --demos` and the learner service's requests accept, one loader for all.
//
//   FILE.csv                          a demonstration CSV (dvpf/io/demonstration_csv.hpp)
//   BAG_DIR                           a dvpf_bag folder (has a metadata.yaml): poses of
//                                     dvpf/vehicle/pose, commands of dvpf/vehicle/cmd_vel
//   BAG_DIR:POSE_TOPIC                other pose topic, commands of dvpf/vehicle/cmd_vel
//   BAG_DIR:POSE_TOPIC,COMMAND_TOPIC  both named; COMMAND_TOPIC empty ("BAG:POSE,"): no
//                                     commands, the executed velocities are the actions
//
// A bag is read by dvpf_bag's library, the code of `dvpf_bag export --csv` (no temporary
// file): one row per pose (header stamp) with the command in effect (zero-order hold), then
// resampled as a CSV is. The demonstration equals, bit for bit, the one read from the CSV that
// `dvpf_bag export --csv` writes of the same bag (named after the folder, as a CSV after its
// stem). A bag without the pose topic, or without any command on the command topic, is an
// error naming the bag and the topic.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "dvpf/core/demonstration.hpp"
#include "dvpf/io/demonstration_csv.hpp"

namespace dvpf::learner {

struct DemoSource {
  std::filesystem::path path;
  bool bag = false;  ///< a bag folder (else a CSV file)
  std::string pose_topic = "dvpf/vehicle/pose";
  std::string command_topic = "dvpf/vehicle/cmd_vel";  ///< "" : executed velocities
};

/// Parses a --demos argument (see the file comment). A path that exists as given is taken as
/// it is (a CSV file or a bag folder); otherwise "DIR:TOPICS" is a bag with topics when DIR is
/// a bag. Throws io::IoError naming the argument: topics after a path that is not a bag, an
/// empty pose topic, a folder that is not a bag (no metadata.yaml).
DemoSource parse_demo_source(const std::string& spec);

/// True when the spec names an existing CSV file or bag folder (the service's request check).
bool demo_source_exists(const std::string& spec);

/// Loads one demonstration (a CSV file or a bag, see the file comment). Throws io::IoError or
/// bag::BagError naming the input and the problem.
core::Demonstration load_demonstration(const std::string& spec,
                                       const io::CsvImportOptions& options);

}  // namespace dvpf::learner
