// Compiled instead of the generated report bundle when node or npm was not found at configure
// time.
#include "voxprm/scene/report_bundle.h"

namespace voxprm::detail {

std::string_view reportBundle() { return {}; }

}  // namespace voxprm::detail
