// Error assertions: the message of the exception a call throws, and EXPECT_THROW_MATCHING, which
// checks the type and that the message contains a piece of text (errors name their input and
// their problem, so tests check the words, not only the type).
#pragma once

#include <gtest/gtest.h>

#include <exception>
#include <string>
#include <typeinfo>

namespace dvpf::testing {

/// The what() of the E that `fn` throws; "" when it returns normally. Any other exception
/// fails the current test and gives "<other exception: ...>".
template <class E, class F>
std::string error_of(F&& fn) {
  try {
    fn();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected " << typeid(E).name() << ", got another exception: " << e.what();
    return std::string("<other exception: ") + e.what() + ">";
  }
  return "";
}

}  // namespace dvpf::testing

/// Expects `statement` to throw `type` with `text` somewhere in its message (one failure
/// either way: nothing thrown, another type, or the text missing).
#define EXPECT_THROW_MATCHING(statement, type, text)                                              \
  do {                                                                                            \
    const std::string dvpf_testing_what_ = ::dvpf::testing::error_of<type>([&] { statement; });   \
    if (dvpf_testing_what_.empty()) {                                                             \
      ADD_FAILURE() << #statement " did not throw " #type;                                        \
    } else if (dvpf_testing_what_.find(text) == std::string::npos) {                              \
      ADD_FAILURE() << #statement " threw \"" << dvpf_testing_what_ << "\", without \"" << (text) \
                    << "\"";                                                                      \
    }                                                                                             \
  } while (false)
