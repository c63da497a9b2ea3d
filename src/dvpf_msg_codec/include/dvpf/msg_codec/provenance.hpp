// Provenance of models and policy fields (msg::Provenance, Common.idl): the content digest of a
// demonstration, a one-line description for logs, and a small text form for files that keep a
// provenance beside a model (the learner's persisted models, the planner's field cache).
//
// Text form (one "key: value" per line, UTF-8, values without newlines or tabs):
//   learner_version: 0.1.0+3e3fca4
//   created_ns: 1766660000000000000
//   host: groundstation
//   job: learn reward
//   request: <client_id> <request_id>
//   demonstration: <steps>\t<digest>\t<name>     (one line per demonstration, in order)
// Unknown keys are an error (the text names the line). Pure functions (no files, no clock).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "dvpf/msg/messages.hpp"
#include "dvpf/msg_codec/error.hpp"

namespace dvpf::msg_codec {

/// FNV-1a 64 of `bytes` (offset basis 14695981039346656037, prime 1099511628211).
std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t state = 14695981039346656037ULL);
/// "fnv1a64:" and the 16 lower-case hex digits of `hash`.
std::string fnv1a64_digest(std::uint64_t hash);

/// One line for logs: version, job, request, host, created, and the demonstrations
/// ("name (steps steps, digest)"), e.g. "learner 0.1.0+3e3fca4, learn reward for c#4 on h at
/// 1766660000000000000 ns, from 2 demonstrations: a.csv (400 steps, fnv1a64:...), ...".
std::string describe(const msg::Provenance& p);

/// The text form (see the file comment). Tabs and newlines in a value become spaces.
std::string provenance_to_text(const msg::Provenance& p);
/// Parses the text form. Throws ConversionError naming `source`, the line and the problem.
msg::Provenance provenance_from_text(std::string_view text, const std::string& source);

}  // namespace dvpf::msg_codec
