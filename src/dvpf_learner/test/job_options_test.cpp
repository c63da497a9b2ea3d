// The job option tables (dvpf/learner/job_options.hpp): one bad value refused with the same
// words by the command line, the service's YAML parameters and a service request, and the
// tables' own consistency.
#include "dvpf/learner/job_options.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "dvpf/learner/learner_service.hpp"
#include "dvpf/transport/inprocess.hpp"

namespace dvpf::learner {
namespace {

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Tests that --gamma 1.5, `reward: {gamma: 1.5}` and a learn-reward request with gamma = 1.5
// are all refused when parsed, with the same problem named after the flag, key or parameter
// (before: only the YAML path checked gamma; the command line and the request failed later,
// inside value iteration).
TEST(JobOptionsTest, BadGammaRefusedIdenticallyByCliYamlAndRequest) {
  const std::string problem = "must be in [0, 1)";
  // Command line: a usage error, exit status 2, before any file is read.
  std::random_device rd;
  const auto dir =
      std::filesystem::temp_directory_path() / ("dvpf_job_options_" + std::to_string(rd()));
  std::filesystem::create_directories(dir);
  const std::string cmd = std::string(DVPF_LEARN_EXE) +
                          " reward --demos none.csv --transition none.dvpf --out p.dvpf "
                          "--json r.json --gamma 1.5 2> " +
                          (dir / "stderr.txt").string();
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string err = read_all(dir / "stderr.txt");
  EXPECT_NE(err.find("--gamma: " + problem), std::string::npos) << err;
  std::filesystem::remove_all(dir);

  // YAML parameters of the service.
  try {
    (void)parse_learner_service_params("reward: {gamma: 1.5}\n", "p.yaml", ".");
    ADD_FAILURE() << "accepted";
  } catch (const std::exception& e) {
    EXPECT_EQ(std::string(e.what()), "p.yaml: reward.gamma: " + problem);
  }

  // A service request.
  auto participant = transport::make_inprocess_participant(29);
  LearnerService service(parse_learner_service_params("", "<defaults>", "."), *participant);
  msg::LearnerRequest r;
  r.correlation = {"test", 1};
  r.kind = static_cast<std::uint8_t>(msg::LearnerRequestKind::kLearnReward);
  r.parameters = {{"gamma", "1.5"}};
  const msg::LearnerReply reply = service.handle(r);
  EXPECT_FALSE(reply.success);
  EXPECT_EQ(reply.error_code, kBadRequest);
  EXPECT_EQ(reply.error_message, "bad request: parameter 'gamma': " + problem);
}

// Tests that every table's keys and flags are unique, every command-line row has a flag, and
// every default passes its own check.
TEST(JobOptionsTest, TablesAreConsistent) {
  const auto check = [](auto table, const auto& defaults) {
    std::set<std::string> keys, flags;
    for (const auto& o : table) {
      SCOPED_TRACE(o.key);
      EXPECT_TRUE(keys.insert(o.key).second);
      if (o.flag != nullptr) {
        EXPECT_TRUE(flags.insert(o.flag).second);
      }
      if ((o.paths & kCommandLine) != 0U) {
        EXPECT_NE(o.flag, nullptr);
      }
      EXPECT_EQ(option_problem(o, defaults), "");
    }
  };
  check(reward_options(), RewardJobOptions{});
  check(vehicle_limit_options(), RewardJobOptions{});
  check(evaluate_options(), EvaluateJobOptions{});
  check(transition_options(), io::DvpfConfig{});
  EXPECT_EQ(options_yaml(evaluate_options(), EvaluateJobOptions{}),
            "seeds: 5, seed: 1, start_noise_m: 0.05");
}

}  // namespace
}  // namespace dvpf::learner
