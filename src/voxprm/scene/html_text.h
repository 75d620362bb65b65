#pragma once
// Internal to the scene layer: the self-contained HTML pages (the viewer, the bench report), each
// a JSON data element and one bundled script, which fetch nothing.
#include <string>
#include <string_view>

namespace voxprm::detail {

/// JSON text made safe inside a <script> element ("</" as "<\/", the same JSON string).
[[nodiscard]] std::string escapeScript(std::string s);

/// Text safe in HTML element content and attribute values.
[[nodiscard]] std::string escapeHtml(const std::string& s);

/// The page: `<title>` from `title` (escaped), a `<script id="data_id"
/// type="application/json">` holding `json` (escaped), then `script` inline. Its
/// Content-Security-Policy forbids every fetch: no connections, external scripts, styles, images
/// or fonts.
[[nodiscard]] std::string htmlPage(const std::string& title, std::string_view data_id,
                                   const std::string& json, std::string_view script);

}  // namespace voxprm::detail
