#include "dvpf/msg_codec/provenance.hpp"

#include <charconv>
#include <cstdio>
#include <system_error>
#include <vector>

namespace dvpf::msg_codec {
namespace {

std::string clean(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  return s;
}

template <class I>
bool parse_int(std::string_view s, I& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && !s.empty();
}

}  // namespace

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t state) {
  for (const char c : bytes) {
    state ^= static_cast<std::uint8_t>(c);
    state *= 1099511628211ULL;
  }
  return state;
}

std::string fnv1a64_digest(std::uint64_t hash) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(hash));
  return std::string("fnv1a64:") + buf;
}

std::string describe(const msg::Provenance& p) {
  std::string s = "learner " + (p.learner_version.empty() ? "(none)" : p.learner_version);
  s += ", " + (p.job.empty() ? std::string("(no job)") : p.job);
  if (!p.request.client_id.empty()) {
    s += " for " + p.request.client_id + "#" + std::to_string(p.request.request_id);
  }
  if (!p.host.empty()) s += " on " + p.host;
  if (p.created_ns != 0) s += " at " + std::to_string(p.created_ns) + " ns";
  s += ", from " + std::to_string(p.demonstrations.size()) + " demonstrations";
  for (std::size_t i = 0; i < p.demonstrations.size(); ++i) {
    const msg::DemonstrationRef& d = p.demonstrations[i];
    s += (i == 0 ? ": " : ", ") + d.name + " (" + std::to_string(d.steps) + " steps, " + d.digest +
         ")";
  }
  return s;
}

std::string provenance_to_text(const msg::Provenance& p) {
  std::string s;
  s += "learner_version: " + clean(p.learner_version) + "\n";
  s += "created_ns: " + std::to_string(p.created_ns) + "\n";
  s += "host: " + clean(p.host) + "\n";
  s += "job: " + clean(p.job) + "\n";
  s += "request: " + clean(p.request.client_id) + " " + std::to_string(p.request.request_id) + "\n";
  for (const msg::DemonstrationRef& d : p.demonstrations) {
    s += "demonstration: " + std::to_string(d.steps) + "\t" + clean(d.digest) + "\t" +
         clean(d.name) + "\n";
  }
  return s;
}

msg::Provenance provenance_from_text(std::string_view text, const std::string& source) {
  msg::Provenance p;
  std::size_t line_no = 0;
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view() : text.substr(nl + 1);
    ++line_no;
    if (line.empty()) continue;
    const auto fail = [&](const std::string& what) {
      return ConversionError(source + ": provenance line " + std::to_string(line_no) + " ('" +
                             std::string(line.substr(0, 80)) + "'): " + what);
    };
    const std::size_t colon = line.find(": ");
    if (colon == std::string_view::npos) throw fail("expected 'key: value'");
    const std::string_view key = line.substr(0, colon);
    const std::string_view value = line.substr(colon + 2);
    if (key == "learner_version") {
      p.learner_version = value;
    } else if (key == "created_ns") {
      if (!parse_int(value, p.created_ns)) throw fail("not an integer");
    } else if (key == "host") {
      p.host = value;
    } else if (key == "job") {
      p.job = value;
    } else if (key == "request") {
      const std::size_t sp = value.rfind(' ');
      if (sp == std::string_view::npos || !parse_int(value.substr(sp + 1), p.request.request_id)) {
        throw fail("expected '<client_id> <request_id>'");
      }
      p.request.client_id = value.substr(0, sp);
    } else if (key == "demonstration") {
      const std::size_t t1 = value.find('\t');
      const std::size_t t2 = t1 == std::string_view::npos ? t1 : value.find('\t', t1 + 1);
      msg::DemonstrationRef d;
      if (t2 == std::string_view::npos || !parse_int(value.substr(0, t1), d.steps)) {
        throw fail("expected '<steps>\\t<digest>\\t<name>'");
      }
      d.digest = value.substr(t1 + 1, t2 - t1 - 1);
      d.name = value.substr(t2 + 1);
      p.demonstrations.push_back(std::move(d));
    } else {
      throw fail("unknown key '" + std::string(key) + "'");
    }
  }
  return p;
}

}  // namespace dvpf::msg_codec
