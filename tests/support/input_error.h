#pragma once
// The message of the InputError a call throws, for tests that assert exact messages.
#include <functional>
#include <string>

#include "voxprm/core/error.h"

namespace voxprm::testing {

/// e.what() of the InputError f throws, or "<no InputError>" when it returns normally.
inline std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

}  // namespace voxprm::testing
