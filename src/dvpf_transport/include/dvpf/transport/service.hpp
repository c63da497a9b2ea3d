// Request / reply over two topics, `<service>/request` and `<service>/reply`, correlated by
// the `correlation` member (client_id + request_id) carried inside the message types, so a
// Cyclone client and a Fast DDS server (or the reverse) interoperate. Progress messages, when
// a service has them, go on `<service>/progress` with the same correlation.
//
// Req and Rep need a `dvpf::msg::Correlation correlation` member (LearnerRequest /
// LearnerReply).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "dvpf/transport/participant.hpp"

namespace dvpf::transport {

template <class M>
concept Correlated = requires(M m) {
  { m.correlation } -> std::convertible_to<msg::Correlation>;
};

/// A client id unique in this process and across hosts: "<host>/<pid>/<counter>".
std::string make_client_id();

inline std::string request_topic(const std::string& service) { return service + "/request"; }
inline std::string reply_topic(const std::string& service) { return service + "/reply"; }
inline std::string progress_topic(const std::string& service) { return service + "/progress"; }

/// Sends requests and waits for their replies. Not thread-safe: use one client per thread.
template <class Req, class Rep>
requires Correlated<Req> && Correlated<Rep>
class ServiceClient {
 public:
  ServiceClient(Participant& p, const std::string& service,
                std::string client_id = make_client_id())
      : client_id_(std::move(client_id)),
        requests_(p.create_publisher<Req>(request_topic(service), Qos::service_request())),
        replies_(p.create_subscriber<Rep>(reply_topic(service), Qos::service_reply())) {}

  const std::string& client_id() const { return client_id_; }

  /// Waits until a server's request reader and reply writer are both matched.
  bool wait_for_server(Duration timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    if (!requests_->wait_for_subscribers(1, timeout)) return false;
    return replies_->wait_for_publishers(
        1, std::max(Duration::zero(), std::chrono::duration_cast<Duration>(
                                          deadline - std::chrono::steady_clock::now())));
  }

  /// Stamps `req.correlation` with this client's id and a new request id and sends it.
  /// Returns the request id, or 0 when the publish failed.
  std::uint64_t send(Req req) {
    req.correlation.client_id = client_id_;
    req.correlation.request_id = ++last_id_;
    return requests_->publish(req) ? req.correlation.request_id : 0;
  }

  /// Waits up to `timeout` for the reply to `request_id`. Replies to this client's other
  /// requests that arrive meanwhile are kept for later calls; replies to other clients are
  /// ignored.
  std::optional<Rep> wait_reply(std::uint64_t request_id, Duration timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (auto it = pending_.find(request_id); it != pending_.end()) {
        Rep r = std::move(it->second);
        pending_.erase(it);
        return r;
      }
      const auto now = std::chrono::steady_clock::now();
      if (now >= deadline) return std::nullopt;
      auto r = replies_->wait_take(std::chrono::duration_cast<Duration>(deadline - now));
      if (r && r->correlation.client_id == client_id_ && r->correlation.request_id <= last_id_) {
        pending_[r->correlation.request_id] = std::move(*r);
      }
    }
  }

  /// wait_for_server + send + wait_reply within one timeout.
  std::optional<Rep> call(Req req, Duration timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    if (!wait_for_server(timeout)) return std::nullopt;
    const std::uint64_t id = send(std::move(req));
    if (id == 0) return std::nullopt;
    return wait_reply(id,
                      std::max(Duration::zero(), std::chrono::duration_cast<Duration>(
                                                     deadline - std::chrono::steady_clock::now())));
  }

  /// Counters of the reply subscriber (rejected replies etc.).
  SubscriberStats reply_stats() const { return replies_->stats(); }

 private:
  std::string client_id_;
  std::uint64_t last_id_ = 0;
  std::unique_ptr<Publisher<Req>> requests_;
  std::unique_ptr<Subscriber<Rep>> replies_;
  std::map<std::uint64_t, Rep> pending_;
};

/// Receives requests on the node's own thread and sends replies. The request topic is
/// transient local (see Qos::service_request), so a request is delivered once even when it
/// was written before the server had fully matched; requests already seen (same client id
/// and request id) are dropped. A restarted server receives again up to 64 recent requests of
/// each client still alive, so requests should be safe to redo.
template <class Req, class Rep>
requires Correlated<Req> && Correlated<Rep>
class ServiceServer {
 public:
  ServiceServer(Participant& p, const std::string& service)
      : requests_(p.create_subscriber<Req>(request_topic(service), Qos::service_request())),
        replies_(p.create_publisher<Rep>(reply_topic(service), Qos::service_reply())) {}

  /// The next valid request, waiting up to `timeout`. Invalid requests (see
  /// dvpf::msg::validate) are dropped and counted in request_stats().
  std::optional<Req> wait_request(Duration timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto now = std::chrono::steady_clock::now();
      auto r = requests_->wait_take(
          std::max(Duration::zero(), std::chrono::duration_cast<Duration>(deadline - now)));
      if (!r) return std::nullopt;
      auto& last = last_seen_[r->correlation.client_id];
      if (r->correlation.request_id > last) {
        last = r->correlation.request_id;
        return r;
      }
      if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    }
  }

  /// Sends `reply` with the correlation of `request`.
  bool reply(const Req& request, Rep reply) {
    reply.correlation = request.correlation;
    return replies_->publish(reply);
  }

  SubscriberStats request_stats() const { return requests_->stats(); }

 private:
  std::unique_ptr<Subscriber<Req>> requests_;
  std::unique_ptr<Publisher<Rep>> replies_;
  std::map<std::string, std::uint64_t> last_seen_;  // highest request id per client
};

}  // namespace dvpf::transport
