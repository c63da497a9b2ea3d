// libFuzzer target: the demonstration CSV importer (parse + resample, both command samplings).
// Contract: any input either parses or throws io::IoError; nothing else escapes, no memory
// error, and what parses satisfies the documented invariants.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "dvpf/io/demonstration_csv.hpp"
#include "dvpf/io/io_error.hpp"

namespace {

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "invariant violated: %s\n", what);
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  dvpf::io::RawTrajectory raw;
  try {
    raw = dvpf::io::parse_demonstration_csv(text, "fuzz.csv");
  } catch (const dvpf::io::IoError&) {
    return 0;
  }
  check(raw.t_s.size() == raw.state.size(), "one state per row");
  check(raw.t_s.size() >= 2, "at least two rows");
  check(raw.command.empty() || raw.command.size() == raw.t_s.size(), "one command per row");
  for (std::size_t i = 0; i < raw.t_s.size(); ++i) {
    check(std::isfinite(raw.t_s[i]), "finite times");
    check(i == 0 || raw.t_s[i] > raw.t_s[i - 1], "strictly increasing times");
    check(raw.state[i].allFinite(), "finite states");
  }
  for (const auto sampling :
       {dvpf::io::CommandSampling::kZeroOrderHold, dvpf::io::CommandSampling::kStepAverage}) {
    try {
      const dvpf::core::Demonstration d = dvpf::io::resample(raw, {0.0625, sampling});
      check(d.state.size() == d.action.size() + 1, "K + 1 states, K actions");
      d.validate();  // std::invalid_argument here would be a crash: resample must not emit it
    } catch (const dvpf::io::IoError&) {
    }
  }
  return 0;
}
