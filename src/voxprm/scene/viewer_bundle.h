#pragma once
// Internal to the scene layer: the viewer's JavaScript (three.js + web/src, bundled by esbuild at
// build time into a generated viewer_bundle.cpp, or empty when the build had no npm).
#include <string_view>

namespace voxprm::detail {

/// The bundled viewer script; empty when voxprm was built without it.
[[nodiscard]] std::string_view viewerBundle();

}  // namespace voxprm::detail
