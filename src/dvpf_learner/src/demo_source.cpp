#include "dvpf/learner/demo_source.hpp"

#include <system_error>

#include "dvpf/bag/export_csv.hpp"
#include "dvpf/io/io_error.hpp"

namespace dvpf::learner {

namespace fs = std::filesystem;

DemoSource parse_demo_source(const std::string& spec) {
  DemoSource s;
  std::error_code ec;
  if (spec.empty()) throw io::IoError({spec}, "empty demonstration path");
  if (fs::exists(spec, ec)) {
    s.path = spec;
    if (fs::is_directory(s.path, ec)) {
      if (!bag::is_bag_dir(s.path)) {
        throw io::IoError({spec},
                          "a folder without metadata.yaml: not a dvpf_bag bag (a crashed "
                          "recording: run `dvpf_bag reindex` on it)");
      }
      s.bag = true;
    }
    return s;
  }
  const std::size_t colon = spec.find(':');
  if (colon == std::string::npos) {
    s.path = spec;  // missing: the CSV loader says so, naming it
    return s;
  }
  s.path = spec.substr(0, colon);
  if (!bag::is_bag_dir(s.path)) {
    throw io::IoError({spec}, "'" + s.path.string() +
                                  "' is not a bag folder (no metadata.yaml), so ':" +
                                  spec.substr(colon + 1) + "' cannot name its topics");
  }
  s.bag = true;
  const std::string topics = spec.substr(colon + 1);
  const std::size_t comma = topics.find(',');
  s.pose_topic = topics.substr(0, comma);
  if (comma != std::string::npos) s.command_topic = topics.substr(comma + 1);
  if (s.pose_topic.empty()) {
    throw io::IoError({spec}, "empty pose topic (BAG_DIR:POSE_TOPIC[,COMMAND_TOPIC])");
  }
  return s;
}

bool demo_source_exists(const std::string& spec) {
  const DemoSource s = parse_demo_source(spec);
  std::error_code ec;
  return s.bag || fs::is_regular_file(s.path, ec);
}

core::Demonstration load_demonstration(const std::string& spec,
                                       const io::CsvImportOptions& options) {
  const DemoSource s = parse_demo_source(spec);
  if (!s.bag) return io::load_demonstration_csv(s.path, options);
  bag::CsvExportOptions topics;
  topics.pose_topic = s.pose_topic;
  topics.command_topic = s.command_topic;
  return bag::load_demonstration(s.path, topics, options);
}

}  // namespace dvpf::learner
