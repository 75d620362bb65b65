#pragma once
// Failure channels (see STYLE.md):
//  - VOXPRM_DEMAND: an always-on check of an internal invariant; a failure is a bug in voxprm.
//  - InputError: bad user input (file, key, value); the CLI prints its message and exits 2.
//  - Normal outcomes (no path, time out) are statuses, never exceptions.
#include <stdexcept>
#include <string>

namespace voxprm {

/// Bad user input. The message is one line naming the file, key and value.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An internal invariant failed (a bug, never the user's fault).
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace detail {
[[noreturn]] void demandFailed(const char* condition, const char* file, int line,
                               const std::string& message);
}  // namespace detail

}  // namespace voxprm

/// Always-on invariant check: throws voxprm::InternalError with the condition and location.
#define VOXPRM_DEMAND(condition, message)                                        \
  do {                                                                           \
    if (!(condition)) [[unlikely]]                                               \
      ::voxprm::detail::demandFailed(#condition, __FILE__, __LINE__, (message)); \
  } while (false)
