// error_message(f): the what() of the motiongen::Error that f throws, for tests that match on
// message text.
#pragma once

#include <string>

#include "motiongen/core/error.hpp"

namespace motiongen::test {

template <class F>
std::string error_message(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "<no motiongen::Error thrown>";
}

}  // namespace motiongen::test
