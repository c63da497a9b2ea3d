// The one rule for a log line that can repeat at the loop rate (a rejected message, a failing
// backend): occurrences 1..first are logged in full, then every `every`-th only.
#pragma once

#include <cstdint>
#include <string>

namespace dvpf::node {

class LogThrottle {
 public:
  /// `first`: occurrences logged in full; `every`: then every every-th (0: none after `first`).
  constexpr LogThrottle(std::uint64_t first, std::uint64_t every) : first_(first), every_(every) {}

  /// Whether occurrence `n` (1-based; 0 never) is logged. For counters kept elsewhere.
  constexpr bool logged(std::uint64_t n) const {
    return n != 0 && (n <= first_ || (every_ != 0 && n % every_ == 0));
  }
  /// Counts one occurrence of the throttle's own counter; true when it is to be logged.
  bool count() { return logged(++occurrences_); }
  /// Occurrences counted by count().
  std::uint64_t occurrences() const { return occurrences_; }

  /// "; logging every 100th from now on" for the last occurrence logged in full (`n` ==
  /// `first`), "" otherwise: the line that tells the reader the log thins out.
  std::string switch_note(std::uint64_t n) const {
    if (n != first_ || n == 0) return {};
    return every_ == 0 ? "; not logging further ones"
                       : "; logging every " + std::to_string(every_) + "th from now on";
  }

  std::uint64_t first() const { return first_; }
  std::uint64_t every() const { return every_; }

 private:
  std::uint64_t first_;
  std::uint64_t every_;
  std::uint64_t occurrences_ = 0;
};

}  // namespace dvpf::node
