#include "voxprm/scene/html_text.h"

namespace voxprm::detail {

std::string escapeScript(std::string s) {
  // "</" can only occur inside JSON strings, where "<\/" is the same string.
  for (std::size_t i = s.find("</"); i != std::string::npos; i = s.find("</", i + 3))
    s.replace(i, 2, "<\\/");
  return s;
}

std::string escapeHtml(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out.push_back(c);
    }
  }
  return out;
}

std::string htmlPage(const std::string& title, std::string_view data_id, const std::string& json,
                     std::string_view script) {
  const std::string data = escapeScript(json);
  std::string page;
  page.reserve(script.size() + data.size() + 1024);
  page +=
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
      "script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data: blob:\">\n"
      "<title>";
  page += escapeHtml(title);
  page += "</title>\n</head>\n<body>\n<script id=\"";
  page += data_id;
  page += "\" type=\"application/json\">";
  page += data;
  page += "</script>\n<script>\n";
  page += script;
  page += "\n</script>\n</body>\n</html>\n";
  return page;
}

}  // namespace voxprm::detail
