#pragma once
// Internal to the scene layer: the bench report's JavaScript (Chart.js, its box plot plug-in and
// web/report, bundled by esbuild at build time into a generated report_bundle.cpp, or empty when
// the build had no npm).
#include <string_view>

namespace voxprm::detail {

/// The bundled report script; empty when voxprm was built without it.
[[nodiscard]] std::string_view reportBundle();

}  // namespace voxprm::detail
