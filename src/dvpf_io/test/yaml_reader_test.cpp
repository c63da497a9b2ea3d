#include "dvpf/io/yaml_reader.hpp"

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace dvpf::io {
namespace {

class TestError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The message of the TestError that `f` throws ("" if it throws none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const TestError& e) {
    return e.what();
  }
  return "";
}

YamlReader reader(NonScalarText non_scalar = NonScalarText::kOmit) {
  return YamlReader("p.yaml", throw_as<TestError>, non_scalar);
}

// Tests that fail() and a syntax error name the source and throw the caller's type.
TEST(YamlReaderTest, MessagesNameSourceAndPath) {
  const YamlReader r = reader();
  EXPECT_EQ(error_of([&] { r.fail("a.b", "must be > 0"); }), "p.yaml: a.b: must be > 0");
  EXPECT_EQ(error_of([&] { (void)r.load("a: [1, 2"); }).rfind("p.yaml: YAML syntax error: ", 0),
            0u);
  EXPECT_TRUE(r.load("").IsNull());
  EXPECT_EQ(YamlReader::join("", "k"), "k");
  EXPECT_EQ(YamlReader::join("a.b", "k"), "a.b.k");
  EXPECT_EQ(r.source(), "p.yaml");
}

// Tests that the default error type is YamlError.
TEST(YamlReaderTest, DefaultErrorIsYamlError) {
  const YamlReader r("d.yaml");
  EXPECT_THROW(r.fail("x", "bad"), YamlError);
}

// Tests that unknown keys are listed with the known ones, and non-mappings rejected.
TEST(YamlReaderTest, UnknownKeys) {
  const YamlReader r = reader();
  const YAML::Node root = r.load("a: 1\nsub: {x: 1, zz: 2}\n");
  EXPECT_NO_THROW(r.check_keys(root, "", {"a", "sub"}));
  EXPECT_EQ(error_of([&] {
              r.check_keys(root, "", {"a", "b"});
            }),
            "p.yaml: sub: unknown key (known: a, b)");
  EXPECT_EQ(error_of([&] {
              r.check_keys(root["sub"], "sub", {"y", "x"});
            }),
            "p.yaml: sub.zz: unknown key (known: x, y)");
  EXPECT_EQ(error_of([&] { r.check_keys(r.load("[1]"), "", {"a"}); }),
            "p.yaml: <document>: expected a mapping");
  EXPECT_EQ(error_of([&] { r.check_keys(root["a"], "a", {"a"}); }),
            "p.yaml: a: expected a mapping");
}

// Tests that a complex (non-scalar) key is an error naming the path, not a yaml-cpp exception
// (found by the yaml and launch fuzz targets).
TEST(YamlReaderTest, RefusesComplexKeys) {
  const YamlReader r = reader();
  EXPECT_EQ(error_of([&] { r.check_keys(r.load("? [a, b]\n: 1\n"), "", {"a"}); }),
            "p.yaml: <document>: a key that is not a scalar");
  const YAML::Node sub = r.load("sub:\n  ? {x: 1}\n  : 2\n");
  EXPECT_EQ(error_of([&] { r.check_keys(sub["sub"], "sub", {"x"}); }),
            "p.yaml: sub: a key that is not a scalar");
}

// Tests typed getters: present keys are read, absent ones keep the value.
TEST(YamlReaderTest, GetReadsPresentKeys) {
  const YamlReader r = reader();
  const YAML::Node m = r.load("d: 2.5\ni: -3\nu: 7\nb: true\ns: hello\n");
  double d = 0.0;
  int i = 0;
  std::uint64_t u = 0;
  bool b = false;
  std::string s;
  EXPECT_TRUE(r.get(m, "", "d", &d));
  EXPECT_TRUE(r.get(m, "", "i", &i));
  EXPECT_TRUE(r.get(m, "", "u", &u));
  EXPECT_TRUE(r.get(m, "", "b", &b));
  EXPECT_TRUE(r.get(m, "", "s", &s));
  EXPECT_DOUBLE_EQ(d, 2.5);
  EXPECT_EQ(i, -3);
  EXPECT_EQ(u, 7u);
  EXPECT_TRUE(b);
  EXPECT_EQ(s, "hello");
  int absent = 42;
  EXPECT_FALSE(r.get(m, "", "nope", &absent));
  EXPECT_EQ(absent, 42);
  EXPECT_EQ(r.value<int>(m["i"], "i", "an integer"), -3);
}

// Tests the wording of type errors, per type and per NonScalarText.
TEST(YamlReaderTest, TypeErrors) {
  const YamlReader r = reader();
  const YAML::Node m = r.load("x: big\nl: [1]\nmp: {a: 1}\nn:\ninf: .inf\nneg: -1\n");
  double d = 0.0;
  int i = 0;
  bool b = false;
  std::uint64_t u = 0;
  std::string s;
  EXPECT_EQ(error_of([&] { r.get(m, "sec", "x", &d); }),
            "p.yaml: sec.x: expected a number, got 'big'");
  EXPECT_EQ(error_of([&] { r.get(m, "", "x", &i); }), "p.yaml: x: expected an integer, got 'big'");
  EXPECT_EQ(error_of([&] { r.get(m, "", "x", &b); }),
            "p.yaml: x: expected true or false, got 'big'");
  EXPECT_EQ(error_of([&] { r.get(m, "", "neg", &u); }),
            "p.yaml: neg: expected a non-negative integer, got '-1'");
  EXPECT_EQ(error_of([&] { r.get(m, "", "neg", &u, "an integer"); }),
            "p.yaml: neg: expected an integer, got '-1'");
  EXPECT_EQ(error_of([&] { r.get(m, "", "inf", &d); }), "p.yaml: inf: must be finite");
  EXPECT_EQ(error_of([&] { r.get(m, "", "l", &s); }), "p.yaml: l: expected a string");
  EXPECT_EQ(error_of([&] { r.get(m, "", "n", &d); }), "p.yaml: n: expected a number");

  const YamlReader nas = reader(NonScalarText::kNotAScalar);
  EXPECT_EQ(error_of([&] { nas.get(m, "", "l", &d); }),
            "p.yaml: l: expected a number, got '<not a scalar>'");
  EXPECT_EQ(error_of([&] { (void)nas.value<bool>(m["mp"], "mp", "true or false"); }),
            "p.yaml: mp: expected true or false, got '<not a scalar>'");

  const YamlReader kind = reader(NonScalarText::kKind);
  EXPECT_EQ(error_of([&] { kind.get(m, "", "l", &i); }),
            "p.yaml: l: expected an integer, got '<sequence>'");
  EXPECT_EQ(error_of([&] { kind.get(m, "", "mp", &i); }),
            "p.yaml: mp: expected an integer, got '<mapping>'");
  EXPECT_EQ(error_of([&] { kind.get(m, "", "n", &s); }),
            "p.yaml: n: expected a string, got '<mapping>'");
}

// Tests that a RaiseIssue gets the parts of every problem (source, key path, problem, the
// node's line and column) and lays the message out itself, as config.cpp and dvpf_sim do.
TEST(YamlReaderTest, RaiseIssueGetsThePartsAndTheLine) {
  const YamlReader r(
      "p.yaml", +[](const YamlIssue& i) {
        throw TestError(i.source + "|" + i.path + "|" + i.problem + "|" + std::to_string(i.line) +
                        ":" + std::to_string(i.column));
      });
  const YAML::Node root = r.load("a: 1\nb:\n  c: big\n");
  double v = 0.0;
  EXPECT_EQ(error_of([&] { r.get(root["b"], "b", "c", &v); }),
            "p.yaml|b.c|expected a number, got 'big'|3:6");
  EXPECT_EQ(error_of([&] { r.check_keys(root, "", {"a"}); }),
            "p.yaml|b|unknown key (known: a)|0:0");
  EXPECT_EQ(error_of([&] { r.fail_at(root["a"], "a", "too small"); }), "p.yaml|a|too small|1:4");
  EXPECT_EQ(error_of([&] { (void)r.load("a: [1,"); }).rfind("p.yaml||YAML syntax error: ", 0), 0U);
}

}  // namespace
}  // namespace dvpf::io
