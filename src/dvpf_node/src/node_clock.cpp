#include "dvpf/node/node_clock.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <string>
#include <thread>

#include "dvpf/node/node_support.hpp"
#include "dvpf/transport/topics.hpp"

namespace dvpf::node {

NodeClock::NodeClock() : state_(std::make_shared<State>()) {}

NodeClock::NodeClock(transport::Participant& participant) : state_(std::make_shared<State>()) {
  transport::SubscriberOptions<msg::Clock> opt;
  opt.on_message = [s = state_](const msg::Clock& c) {
    s->now_ns.store(c.clock_ns);
    s->received.fetch_add(1);
  };
  subscriber_ = participant.create_subscriber<msg::Clock>(topics::kClock, topics::clock_qos(),
                                                          std::move(opt));
}

NodeClock::~NodeClock() = default;

const NodeClock& NodeClock::system() {
  static const NodeClock clock;
  return clock;
}

std::int64_t NodeClock::now_ns() const {
  return subscriber_ ? state_->now_ns.load() : system_now_ns();
}

bool NodeClock::wait_started(std::chrono::nanoseconds timeout) const {
  if (!subscriber_) return true;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (state_->received.load() == 0) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));  // polling, as wait_for_publishers
  }
  return true;
}

bool parse_bool_env(const char* name, const char* value) {
  std::string v(value ? value : "");
  std::transform(v.begin(), v.end(), v.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (v == "1" || v == "true" || v == "yes" || v == "on") return true;
  if (v == "0" || v == "false" || v == "no" || v == "off") return false;
  throw std::invalid_argument(std::string(name) + "='" + (value ? value : "") +
                              "': expected 1/true/yes/on or 0/false/no/off");
}

}  // namespace dvpf::node
