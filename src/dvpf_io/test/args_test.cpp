#include "dvpf/io/args.hpp"

#include <array>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/io/log.hpp"
#include "dvpf/io/stop_signal.hpp"

namespace dvpf::io {
namespace {

struct Opts {
  std::vector<std::string> demos;
  std::string out;
  int epochs = 30;
  double dt = 0.0625;
  std::uint64_t seed = 1;
  bool verbose = false;
};

ArgParser make_parser(Opts& o) {
  ArgParser p("tool sub", "Does things.");
  p.list("--demos", "FILE", "inputs", &o.demos).required();
  p.option("--out", "PATH", "output", &o.out).required();
  p.option("--epochs", "N", "epochs", &o.epochs);
  p.option("--dt", "S", "step", &o.dt);
  p.option("--seed", "N", "seed", &o.seed);
  p.flag("--verbose", "more output", &o.verbose);
  add_log_level_option(p);
  return p;
}

std::string usage_error(std::vector<std::string> args) {
  Opts o;
  ArgParser p = make_parser(o);
  try {
    p.parse(args);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

// Tests that values, lists, flags and --name=value parse into the bound variables.
TEST(ArgParserTest, ParsesOptions) {
  Opts o;
  ArgParser p = make_parser(o);
  const std::vector<std::string> args = {
      "--demos", "a.csv", "b.csv",     "c.csv",  "--out=m.dvpf",         "--epochs",    "5",
      "--dt",    "0.1",   "--verbose", "--seed", "18446744073709551615", "--log-level", "warn"};
  ASSERT_TRUE(p.parse(args));
  EXPECT_EQ(o.demos, (std::vector<std::string>{"a.csv", "b.csv", "c.csv"}));
  EXPECT_EQ(o.out, "m.dvpf");
  EXPECT_EQ(o.epochs, 5);
  EXPECT_DOUBLE_EQ(o.dt, 0.1);
  EXPECT_EQ(o.seed, 18446744073709551615ULL);
  EXPECT_TRUE(o.verbose);
  EXPECT_TRUE(p.given("--epochs"));
  EXPECT_EQ(log_level(), LogLevel::kWarn);
  set_log_level(LogLevel::kInfo);
}

// Tests that --help returns false without validating, and the help names every option.
TEST(ArgParserTest, HelpSkipsValidation) {
  Opts o;
  ArgParser p = make_parser(o);
  const std::vector<std::string> args = {"--bogus", "--help"};
  EXPECT_FALSE(p.parse(args));
  const std::string h = p.help();
  for (const char* s : {"usage: tool sub --demos FILE... --out PATH [--epochs N]", "--dt S",
                        "--verbose", "--log-level LEVEL", "(required)", "Does things."}) {
    EXPECT_NE(h.find(s), std::string::npos) << s << " in\n" << h;
  }
}

// Tests that command-line mistakes throw UsageError naming the option.
TEST(ArgParserTest, RejectsMistakes) {
  EXPECT_EQ(usage_error({"--out", "m"}), "missing required option --demos");
  EXPECT_EQ(usage_error({"--demos", "--out", "m"}), "--demos needs a value (FILE)");
  EXPECT_EQ(usage_error({"--demos", "a", "--out", "m", "--bogus"}), "unknown option '--bogus'");
  EXPECT_EQ(usage_error({"stray", "--demos", "a", "--out", "m"}), "unexpected argument 'stray'");
  EXPECT_EQ(usage_error({"--demos", "a", "--out", "m", "--epochs", "many"}),
            "--epochs: expected an integer, got 'many'");
  EXPECT_EQ(usage_error({"--demos", "a", "--out", "m", "--epochs", "3.5"}),
            "--epochs: expected an integer, got '3.5'");
  EXPECT_EQ(usage_error({"--demos", "a", "--out", "m", "--dt", "nan"}),
            "--dt: expected a finite number, got 'nan'");
  EXPECT_EQ(usage_error({"--demos", "a", "--out", "m", "--seed", "-1"}),
            "--seed: expected an integer, got '-1'");
  EXPECT_EQ(usage_error({"--demos", "a", "--out", "m", "--verbose=yes"}),
            "--verbose takes no value");
  EXPECT_NE(usage_error({"--demos", "a", "--out", "m", "--log-level", "loud"}).find("--log-level"),
            std::string::npos);
}

int argv_run(const std::vector<const char*>& argv, std::span<const Subcommand> cmds) {
  return run_subcommands("tool", "A tool.", cmds, static_cast<int>(argv.size()), argv.data());
}

// Tests that run_subcommands dispatches and maps errors to exit statuses.
TEST(RunSubcommandsTest, DispatchesAndMapsExitStatus) {
  std::ostringstream log;
  set_log_stream(&log);
  std::vector<std::string> seen;
  const std::array<Subcommand, 4> cmds = {
      Subcommand{"ok", "succeeds",
                 [&](std::span<const std::string> a) {
                   seen.assign(a.begin(), a.end());
                   return 0;
                 }},
      Subcommand{"usage", "bad usage",
                 [](std::span<const std::string>) -> int { throw UsageError("nope"); }},
      Subcommand{"fail", "fails",
                 [](std::span<const std::string>) -> int { throw std::runtime_error("boom"); }},
      Subcommand{"stop", "interrupted",
                 [](std::span<const std::string>) -> int { throw StopRequested{15}; }},
  };
  EXPECT_EQ(argv_run({"tool", "ok", "--x", "1"}, cmds), 0);
  EXPECT_EQ(seen, (std::vector<std::string>{"--x", "1"}));
  EXPECT_EQ(argv_run({"tool", "usage"}, cmds), 2);
  EXPECT_EQ(argv_run({"tool", "fail"}, cmds), 1);
  EXPECT_NE(log.str().find("[error] boom"), std::string::npos);
  EXPECT_EQ(argv_run({"tool", "stop"}, cmds), 128 + 15);
  EXPECT_EQ(argv_run({"tool", "nosuch"}, cmds), 2);
  EXPECT_EQ(argv_run({"tool"}, cmds), 2);
  EXPECT_EQ(argv_run({"tool", "--help"}, cmds), 0);
  set_log_stream(nullptr);
}

}  // namespace
}  // namespace dvpf::io
