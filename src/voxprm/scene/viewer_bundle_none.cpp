// Compiled instead of the generated bundle when node or npm was not found at configure time.
#include "voxprm/scene/viewer_bundle.h"

namespace voxprm::detail {

std::string_view viewerBundle() { return {}; }

}  // namespace voxprm::detail
