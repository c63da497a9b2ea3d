#include "dvpf/io/args.hpp"

#include <charconv>
#include <cmath>
#include <iostream>
#include <sstream>

#include "dvpf/io/log.hpp"
#include "dvpf/io/stop_signal.hpp"

namespace dvpf::io {
namespace {

template <class T>
T parse_number(const std::string& name, const std::string& text) {
  T v{};
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  bool ok = ec == std::errc() && p == end && !text.empty();
  if constexpr (std::is_floating_point_v<T>) ok = ok && std::isfinite(v);
  if (!ok) {
    throw UsageError(name + ": expected " +
                     (std::is_floating_point_v<T> ? "a finite number" : "an integer") + ", got '" +
                     text + "'");
  }
  return v;
}

}  // namespace

ArgParser::ArgParser(std::string usage_name, std::string description)
    : usage_name_(std::move(usage_name)), description_(std::move(description)) {}

ArgParser& ArgParser::option(const std::string& name, const std::string& metavar,
                             const std::string& help, std::string* out) {
  opts_.push_back(
      {name, metavar, help, Opt::Kind::kValue, [out](const std::string& v) { *out = v; }});
  return *this;
}
ArgParser& ArgParser::option(const std::string& name, const std::string& metavar,
                             const std::string& help, int* out) {
  opts_.push_back({name, metavar, help, Opt::Kind::kValue,
                   [out, name](const std::string& v) { *out = parse_number<int>(name, v); }});
  return *this;
}
ArgParser& ArgParser::option(const std::string& name, const std::string& metavar,
                             const std::string& help, double* out) {
  opts_.push_back({name, metavar, help, Opt::Kind::kValue,
                   [out, name](const std::string& v) { *out = parse_number<double>(name, v); }});
  return *this;
}
ArgParser& ArgParser::option(const std::string& name, const std::string& metavar,
                             const std::string& help, std::uint64_t* out) {
  opts_.push_back({name, metavar, help, Opt::Kind::kValue, [out, name](const std::string& v) {
                     *out = parse_number<std::uint64_t>(name, v);
                   }});
  return *this;
}
ArgParser& ArgParser::list(const std::string& name, const std::string& metavar,
                           const std::string& help, std::vector<std::string>* out) {
  opts_.push_back(
      {name, metavar, help, Opt::Kind::kList, [out](const std::string& v) { out->push_back(v); }});
  return *this;
}
ArgParser& ArgParser::flag(const std::string& name, const std::string& help, bool* out) {
  opts_.push_back({name, "", help, Opt::Kind::kFlag, [out](const std::string&) { *out = true; }});
  return *this;
}
ArgParser& ArgParser::required() {
  if (!opts_.empty()) opts_.back().required = true;
  return *this;
}

ArgParser::Opt& ArgParser::find(std::string_view name) {
  for (Opt& o : opts_) {
    if (o.name == name) return o;
  }
  throw UsageError("unknown option '" + std::string(name) + "'");
}

bool ArgParser::given(std::string_view name) const {
  for (const Opt& o : opts_) {
    if (o.name == name) return o.given;
  }
  return false;
}

bool ArgParser::parse(std::span<const std::string> args) {
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") return false;
  }
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0) {
      throw UsageError("unexpected argument '" + a + "'");
    }
    const std::size_t eq = a.find('=');
    const std::string name = a.substr(0, eq);
    Opt& o = find(name);
    o.given = true;
    if (o.kind == Opt::Kind::kFlag) {
      if (eq != std::string::npos) throw UsageError(name + " takes no value");
      o.set("");
      continue;
    }
    if (eq != std::string::npos) {
      o.set(a.substr(eq + 1));
      continue;
    }
    const auto is_value = [&](std::size_t k) {
      return k < args.size() && args[k].rfind("--", 0) != 0;
    };
    if (!is_value(i + 1)) throw UsageError(name + " needs a value (" + o.metavar + ")");
    o.set(args[++i]);
    if (o.kind == Opt::Kind::kList) {
      while (is_value(i + 1)) o.set(args[++i]);
    }
  }
  for (const Opt& o : opts_) {
    if (o.required && !o.given) throw UsageError("missing required option " + o.name);
  }
  return true;
}

std::string ArgParser::help() const {
  std::ostringstream out;
  out << "usage: " << usage_name_;
  for (const Opt& o : opts_) {
    out << ' ' << (o.required ? "" : "[") << o.name;
    if (o.kind != Opt::Kind::kFlag) out << ' ' << o.metavar;
    if (o.kind == Opt::Kind::kList) out << "...";
    out << (o.required ? "" : "]");
  }
  out << "\n\n" << description_ << "\n\noptions:\n";
  for (const Opt& o : opts_) {
    std::string head = "  " + o.name;
    if (o.kind != Opt::Kind::kFlag) head += ' ' + o.metavar;
    if (o.kind == Opt::Kind::kList) head += "...";
    if (head.size() < 28)
      head.resize(28, ' ');
    else
      head += "\n" + std::string(28, ' ');
    out << head << o.help << (o.required ? " (required)" : "") << '\n';
  }
  out << "  --help                    this help\n";
  return out.str();
}

ArgParser& ArgParser::custom(const std::string& name, const std::string& metavar,
                             const std::string& help,
                             std::function<void(const std::string&)> apply) {
  opts_.push_back({name, metavar, help, Opt::Kind::kValue, std::move(apply)});
  return *this;
}

void add_log_level_option(ArgParser& parser) {
  parser.custom("--log-level", "LEVEL", "debug, info, warn or error (default info)",
                [](const std::string& v) {
                  try {
                    set_log_level(parse_log_level(v));
                  } catch (const std::invalid_argument& e) {
                    throw UsageError(std::string("--log-level: ") + e.what());
                  }
                });
}

int run_subcommands(const std::string& program, const std::string& description,
                    std::span<const Subcommand> commands, int argc, const char* const* argv) {
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  const auto usage = [&](std::ostream& out) {
    out << "usage: " << program << " <command> [options]\n\n" << description << "\n\ncommands:\n";
    for (const Subcommand& c : commands) {
      std::string head = "  " + c.name;
      if (head.size() < 16) head.resize(16, ' ');
      out << head << c.summary << '\n';
    }
    out << "\nRun '" << program << " <command> --help' for the options of a command.\n";
  };
  if (args.empty()) {
    usage(std::cerr);
    return 2;
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    usage(std::cout);
    return 0;
  }
  const Subcommand* cmd = nullptr;
  for (const Subcommand& c : commands) {
    if (c.name == args[0]) cmd = &c;
  }
  if (cmd == nullptr) {
    std::cerr << program << ": unknown command '" << args[0] << "'\n\n";
    usage(std::cerr);
    return 2;
  }
  install_stop_handlers();
  try {
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    return cmd->run(rest);
  } catch (const UsageError& e) {
    std::cerr << program << ' ' << cmd->name << ": " << e.what() << "\n(see '" << program << ' '
              << cmd->name << " --help')\n";
    return 2;
  } catch (const StopRequested& s) {
    log_warn("interrupted by signal ", s.signal, "; stopped without writing outputs");
    return 128 + s.signal;
  } catch (const std::exception& e) {
    log_error(e.what());
    return 1;
  }
}

}  // namespace dvpf::io
