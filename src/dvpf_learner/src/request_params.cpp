#include "request_params.hpp"

#include <cmath>
#include <exception>

namespace dvpf::learner {

RequestParams::RequestParams(const std::vector<msg::KeyValue>& kv,
                             const std::vector<std::string>& allowed) {
  for (const msg::KeyValue& p : kv) {
    bool ok = false;
    for (const std::string& a : allowed) ok = ok || p.key == a;
    if (!ok) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw BadRequest("unknown parameter '" + p.key + "' (this request takes: " + list + ")");
    }
    if (values_.count(p.key) != 0) throw BadRequest("parameter '" + p.key + "' given twice");
    values_[p.key] = p.value;
  }
}

const std::string* RequestParams::find(const std::string& key) const {
  const auto it = values_.find(key);
  return it == values_.end() ? nullptr : &it->second;
}

void RequestParams::get(const std::string& key, std::string* out) const {
  if (const std::string* v = find(key)) *out = *v;
}

void RequestParams::get(const std::string& key, double* out) const {
  if (const std::string* v = find(key)) {
    std::size_t used = 0;
    double d = 0.0;
    try {
      d = std::stod(*v, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != v->size() || !std::isfinite(d)) {
      throw BadRequest("parameter '" + key + "': expected a number, got '" + *v + "'");
    }
    *out = d;
  }
}

void RequestParams::get(const std::string& key, int* out) const {
  double d = *out;
  get(key, &d);
  if (d != static_cast<double>(static_cast<int>(d))) {
    throw BadRequest("parameter '" + key + "': expected an integer, got '" + *find(key) + "'");
  }
  *out = static_cast<int>(d);
}

void RequestParams::get(const std::string& key, std::uint64_t* out) const {
  int v = static_cast<int>(*out);
  get(key, &v);
  if (v < 0) throw BadRequest("parameter '" + key + "': must be >= 0");
  *out = static_cast<std::uint64_t>(v);
}

}  // namespace dvpf::learner
