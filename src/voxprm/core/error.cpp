#include "voxprm/core/error.h"

namespace voxprm::detail {

void demandFailed(const char* condition, const char* file, int line, const std::string& message) {
  throw InternalError(std::string("internal error: ") + message + " (" + condition + " at " + file +
                      ":" + std::to_string(line) + ")");
}

}  // namespace voxprm::detail
