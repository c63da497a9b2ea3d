// Private to dvpf_learner: the parameters of a learner service request (msg::KeyValue
// strings), typed, unknown keys rejected, and the job option tables read from them.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "dvpf/learner/job_options.hpp"
#include "dvpf/msg/messages.hpp"

namespace dvpf::learner {

/// A request that cannot be served as asked (the reply's kBadRequest).
class BadRequest : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RequestParams {
 public:
  /// Throws BadRequest for a key not in `allowed` (naming what the request takes) or a key
  /// given twice.
  RequestParams(const std::vector<msg::KeyValue>& kv, const std::vector<std::string>& allowed);

  const std::string* find(const std::string& key) const;
  /// The value of `key` into *out when given (else *out is left alone). Throws BadRequest
  /// "parameter '<key>': expected a number|an integer, got '<text>'" or "must be >= 0".
  void get(const std::string& key, std::string* out) const;
  void get(const std::string& key, double* out) const;
  void get(const std::string& key, int* out) const;
  void get(const std::string& key, std::uint64_t* out) const;

 private:
  std::map<std::string, std::string> values_;
};

/// `extra` followed by the keys of the table's request options, in table order.
template <class Options>
std::vector<std::string> request_keys(std::vector<std::string> extra,
                                      std::span<const JobOption<Options>> table) {
  for (const JobOption<Options>& o : table) {
    if ((o.paths & kRequest) != 0U) extra.emplace_back(o.key);
  }
  return extra;
}

/// Reads the table's request options that `params` has into *out, each checked when read:
/// BadRequest "parameter '<key>': <problem>".
template <class Options>
void read_request_options(const RequestParams& params, std::span<const JobOption<Options>> table,
                          Options* out) {
  for (const JobOption<Options>& o : table) {
    if ((o.paths & kRequest) == 0U || params.find(o.key) == nullptr) continue;
    std::visit([&](auto field) { params.get(o.key, &field(*out)); }, o.field);
    if (const std::string problem = option_problem(o, *out); !problem.empty()) {
      throw BadRequest("parameter '" + std::string(o.key) + "': " + problem);
    }
  }
}

}  // namespace dvpf::learner
