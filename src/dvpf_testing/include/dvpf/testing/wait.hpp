// Condition waits with timeouts: tests wait on what they need, never with bare sleeps.
#pragma once

#include <chrono>
#include <functional>
#include <thread>

namespace dvpf::testing {

using Clock = std::chrono::steady_clock;

/// Polls `pred` every 5 ms until it holds or `timeout` passes; returns its last value.
inline bool wait_until(const std::function<bool()>& pred, Clock::duration timeout) {
  const auto deadline = Clock::now() + timeout;
  while (!pred()) {
    if (Clock::now() >= deadline) return pred();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace dvpf::testing
