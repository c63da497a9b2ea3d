#include "dvpf/bag/type_registry.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "idl_sources.hpp"

namespace dvpf::bag {

std::string ros_type_name(std::string_view dds_name) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t p = dds_name.find("::", start);
    parts.emplace_back(dds_name.substr(start, p == std::string_view::npos ? p : p - start));
    if (p == std::string_view::npos) break;
    start = p + 2;
  }
  if (parts.size() == 1) return parts[0];
  // ROS 2's DDS names: pkg::msg::dds_::Type_ -> pkg/msg/Type.
  if (parts.size() == 4 && parts[2] == "dds_" && !parts[3].empty() && parts[3].back() == '_') {
    return parts[0] + "/" + parts[1] + "/" + parts[3].substr(0, parts[3].size() - 1);
  }
  if (parts.size() == 2) return parts[0] + "/msg/" + parts[1];
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : "/") + p;
  return out;
}

std::string dds_type_name(std::string_view ros_name) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t p = ros_name.find('/', start);
    parts.emplace_back(ros_name.substr(start, p == std::string_view::npos ? p : p - start));
    if (p == std::string_view::npos) break;
    start = p + 1;
  }
  if (parts.size() == 3 && parts[1] == "msg") return parts[0] + "::" + parts[2];
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : "::") + p;
  return out;
}

namespace {

struct Block {
  std::string module;
  std::string name;
  std::string text;        // as written, with its leading comment lines
  std::string normalized;  // comments removed, white space collapsed
  std::vector<std::string> tokens;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::string normalize(const std::vector<std::string>& lines) {
  std::string joined;
  for (std::string l : lines) {
    if (const auto c = l.find("//"); c != std::string::npos) l.resize(c);
    joined += l + " ";
  }
  std::string out;
  bool space = false;
  for (char ch : joined) {
    if (std::isspace(static_cast<unsigned char>(ch))) {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += ch;
  }
  return out;
}

std::vector<std::string> identifiers(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : s + " ") {
    if (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_') {
      cur += ch;
    } else if (!cur.empty()) {
      out.push_back(cur);
      cur.clear();
    }
  }
  return out;
}

std::vector<Block> parse_blocks() {
  static const std::regex module_re(R"(^\s*module\s+(\w+))");
  static const std::regex struct_re(R"(\bstruct\s+(\w+))");
  std::vector<Block> blocks;
  for (const auto& src : detail::idl_sources()) {
    std::istringstream in{std::string(src.text)};
    std::string line, module;
    std::vector<std::string> pending, body;
    bool in_struct = false;
    Block cur;
    while (std::getline(in, line)) {
      std::smatch m;
      const std::string t = trim(line);
      if (in_struct) {
        body.push_back(line);
        if (t.rfind("};", 0) == 0) {
          in_struct = false;
          cur.normalized = normalize(body);
          cur.tokens = identifiers(cur.normalized);
          std::string text;
          for (const auto& l : pending) text += l + "\n";
          for (const auto& l : body) text += l + "\n";
          cur.text = text;
          blocks.push_back(cur);
          pending.clear();
          body.clear();
        }
        continue;
      }
      const std::string code = line.substr(0, line.find("//"));  // not in comments
      if (std::regex_search(code, m, module_re)) {
        module = m[1];
        pending.clear();
      } else if (std::regex_search(code, m, struct_re)) {
        cur = Block{};
        cur.module = module;
        cur.name = m[1];
        body = {line};
        in_struct = t.find("};") == std::string::npos;
        if (!in_struct) {
          cur.normalized = normalize(body);
          cur.tokens = identifiers(cur.normalized);
          cur.text = line + "\n";
          blocks.push_back(cur);
          pending.clear();
        }
      } else if (t.rfind("//", 0) == 0) {
        pending.push_back(line);
      } else {
        pending.clear();
      }
    }
  }
  return blocks;
}

const std::map<std::string, TypeDefinition>& registry() {
  static const std::map<std::string, TypeDefinition> reg = [] {
    const std::vector<Block> blocks = parse_blocks();
    std::map<std::string, const Block*> by_name;  // module::Name
    for (const auto& b : blocks) by_name[b.module + "::" + b.name] = &b;
    std::map<std::string, TypeDefinition> out;
    for (const auto& b : blocks) {
      // The struct and, depth first, every struct of its module it names.
      std::vector<const Block*> order;
      std::set<std::string> seen;
      std::vector<const Block*> stack = {&b};
      while (!stack.empty()) {
        const Block* x = stack.back();
        stack.pop_back();
        if (!seen.insert(x->module + "::" + x->name).second) continue;
        order.push_back(x);
        std::vector<const Block*> deps;
        for (std::size_t i = 2; i < x->tokens.size(); ++i) {  // after "struct Name"
          auto it = by_name.find(x->module + "::" + x->tokens[i]);
          if (it != by_name.end() && it->second != x) deps.push_back(it->second);
        }
        for (auto it = deps.rbegin(); it != deps.rend(); ++it) stack.push_back(*it);
      }
      TypeDefinition d;
      d.dds_name = b.module + "::" + b.name;
      d.ros_name = ros_type_name(d.dds_name);
      d.encoding = "ros2idl";
      std::string hashed;
      for (const Block* x : order) {
        d.text +=
            std::string(80, '=') + "\nIDL: " + ros_type_name(x->module + "::" + x->name) + "\n";
        if (x == &b) d.text += "// DDS type name: " + d.dds_name + "\n";
        d.text += "module " + x->module + " {\n\n" + x->text + "\n};\n";
        hashed += x->module + " " + x->normalized + "\n";
      }
      d.hash = "DVPF01_" + sha256_hex(hashed);
      out[d.dds_name] = d;
    }
    return out;
  }();
  return reg;
}

}  // namespace

std::optional<TypeDefinition> definition_of(std::string_view type_name) {
  const std::string dds = type_name.find('/') != std::string_view::npos ? dds_type_name(type_name)
                                                                        : std::string(type_name);
  const auto& reg = registry();
  if (auto it = reg.find(dds); it != reg.end()) return it->second;
  return std::nullopt;
}

std::optional<std::string> dds_name_in_definition(std::string_view text) {
  static const std::string key = "// DDS type name: ";
  const auto p = text.find(key);
  if (p == std::string_view::npos) return std::nullopt;
  const auto e = text.find('\n', p);
  return std::string(
      text.substr(p + key.size(), e == std::string_view::npos ? e : e - p - key.size()));
}

}  // namespace dvpf::bag
