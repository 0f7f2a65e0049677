// GoogleTest predicate for the math tests: the call throws egomi::math::MathError and its
// message contains a given fragment (error messages are part of the contract).
#pragma once

#include <string_view>

#include <gtest/gtest.h>

#include "services/math/math_error.hpp"

namespace egomi::math::test_support {

template <typename Callable>
::testing::AssertionResult throws_math_error(Callable&& call, std::string_view fragment) {
  try {
    call();
  } catch (const MathError& e) {
    if (std::string_view(e.what()).find(fragment) != std::string_view::npos) {
      return ::testing::AssertionSuccess() << e.what();
    }
    return ::testing::AssertionFailure()
           << "MathError '" << e.what() << "' does not contain '" << fragment << "'";
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw another exception: " << e.what();
  }
  return ::testing::AssertionFailure() << "did not throw (expected '" << fragment << "')";
}

}  // namespace egomi::math::test_support
