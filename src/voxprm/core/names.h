#pragma once
// Name lists in messages: "unknown sampler 'x' (valid: uniform, gaussian)".
#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "voxprm/core/error.h"

namespace voxprm {

/// "a, b, c".
[[nodiscard]] inline std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// @throws InputError "<prefix>unknown <kind> '<name>' (valid: <valid...>)" unless name is valid.
inline void requireKnown(std::string_view kind, std::string_view name,
                         const std::vector<std::string>& valid, std::string_view prefix = {}) {
  if (std::find(valid.begin(), valid.end(), name) != valid.end()) return;
  throw InputError(std::string(prefix) + "unknown " + std::string(kind) + " '" + std::string(name) +
                   "' (valid: " + joinNames(valid) + ")");
}

}  // namespace voxprm
