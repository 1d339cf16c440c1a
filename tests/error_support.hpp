#pragma once
// The message of the InputError a call throws, for tests that check what it says.
#include <string>

#include "gyronoise/core/error.hpp"

namespace gyronoise::test {

/// The InputError message of f(), or "" if it does not throw one.
template <class F>
std::string input_error_of(const F& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace gyronoise::test
