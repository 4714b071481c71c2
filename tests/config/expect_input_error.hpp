#pragma once
// EXPECT_INPUT_ERROR(statement, {"part", ...}): the statement throws granmd::InputError and its
// message contains every part (the key name, mostly), so a test fails if the error is of the wrong
// kind or does not point the user at the offending key.
#include <gtest/gtest.h>

#include <initializer_list>
#include <string>
#include <string_view>

#include "granmd/core/error.hpp"

namespace granmd::test {

template <class F>
::testing::AssertionResult throws_input_error(F&& f,
                                              std::initializer_list<std::string_view> parts) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const auto part : parts) {
      if (message.find(part) == std::string::npos) {
        return ::testing::AssertionFailure() << "message lacks \"" << part << "\": " << message;
      }
    }
    return ::testing::AssertionSuccess() << message;
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw a non-InputError: " << e.what();
  }
  return ::testing::AssertionFailure() << "did not throw";
}

}  // namespace granmd::test

#define EXPECT_INPUT_ERROR(statement, ...) \
  EXPECT_TRUE(::granmd::test::throws_input_error([&] { (void)(statement); }, __VA_ARGS__))
