// The message of what a call throws, for tests that check a refusal's words.
#pragma once

#include <exception>
#include <string>

namespace motion::testing_support {

// f()'s exception message, or "(no error)" when it returns.
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace motion::testing_support
