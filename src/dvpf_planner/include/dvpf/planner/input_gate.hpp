// The planner's input gate: which input stream the planner acts on, free of DDS and clocks.
//
// Any participant on the domain can publish a belief or a pose. A well-formed sample of another
// lattice, or one stamped far from the stream the planner is following (a stamp near INT64_MAX
// would make the expert's time law jump to its end), must not become a command. The gate
// follows one stream: its lattice (beliefs; none for poses) and its latest stamp. A sample
// fits when it is of the same lattice and stamped within max_stamp_jump_s of the latest stamp
// (either way); it is admitted. A sample that does not fit is refused and counted, unless
// confirm_after consecutive such samples agree with each other (same lattice, stamps in order
// and within the jump of each other): then they are the stream (a tracker restarted with
// another lattice, a vehicle whose clock was reset) and the latest of them is admitted. One
// fitting sample ends a run of misfits, so a rogue's stray samples between the real stream's
// never confirm themselves; a rogue that out-publishes the real stream is DDS Security's to stop
// (docs/ARCHITECTURE.md, security).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "dvpf/core/duration.hpp"
#include "dvpf/msg/messages.hpp"

namespace dvpf::planner {

struct InputGateOptions {
  /// Largest stamp change (s, either way) between samples of one stream.
  double max_stamp_jump_s = 5.0;
  /// Consecutive mutually consistent misfits that are taken as the new stream (>= 1; 1 = follow
  /// every sample, i.e. no gate).
  std::uint32_t confirm_after = 8;

  /// Throws std::invalid_argument naming the field.
  void validate() const {
    if (!(max_stamp_jump_s > 0.0) || !(max_stamp_jump_s <= 1e6)) {
      throw std::invalid_argument("input_gate.max_stamp_jump_s = " +
                                  std::to_string(max_stamp_jump_s) + ": must be in (0, 1e6]");
    }
    if (confirm_after < 1) {
      throw std::invalid_argument("input_gate.confirm_after = 0: must be >= 1");
    }
  }
};

struct InputGateCounters {
  std::uint64_t refused = 0;   ///< samples that did not fit the stream
  std::uint64_t switches = 0;  ///< times a run of misfits became the stream
};

class InputGate {
 public:
  /// Throws std::invalid_argument on bad options.
  explicit InputGate(const InputGateOptions& options = {}) : options_(options) {
    options_.validate();
    max_jump_ns_ = core::to_nanos(options_.max_stamp_jump_s);
  }

  /// True: act on this sample. `lattice` is the belief's, nullopt for a pose.
  bool admit(std::int64_t stamp_ns, const std::optional<msg::LatticeSpec>& lattice) {
    if (!stream_) {
      stream_ = Stream{lattice, stamp_ns};
      return true;
    }
    if (fits(*stream_, stamp_ns, lattice, false)) {
      if (stamp_ns > stream_->latest_ns) stream_->latest_ns = stamp_ns;
      candidate_.reset();
      run_ = 0;
      return true;
    }
    if (candidate_ && fits(*candidate_, stamp_ns, lattice, true)) {
      candidate_->latest_ns = stamp_ns;
      ++run_;
    } else {
      candidate_ = Stream{lattice, stamp_ns};
      run_ = 1;
    }
    if (run_ >= options_.confirm_after) {
      stream_ = candidate_;
      candidate_.reset();
      run_ = 0;
      ++counters_.switches;
      return true;
    }
    ++counters_.refused;
    return false;
  }

  const InputGateCounters& counters() const { return counters_; }
  const InputGateOptions& options() const { return options_; }

 private:
  struct Stream {
    std::optional<msg::LatticeSpec> lattice;
    std::int64_t latest_ns = 0;
  };

  bool fits(const Stream& s, std::int64_t stamp_ns, const std::optional<msg::LatticeSpec>& lattice,
            bool in_order) const {
    if (s.lattice != lattice) return false;
    // Differences of int64 stamps near the limits overflow: compare in long double.
    const long double d =
        static_cast<long double>(stamp_ns) - static_cast<long double>(s.latest_ns);
    if (in_order && d < 0) return false;
    return d <= max_jump_ns_ && d >= -static_cast<long double>(max_jump_ns_);
  }

  InputGateOptions options_;
  std::int64_t max_jump_ns_ = 0;
  std::optional<Stream> stream_;
  std::optional<Stream> candidate_;
  std::uint32_t run_ = 0;
  InputGateCounters counters_;
};

}  // namespace dvpf::planner
