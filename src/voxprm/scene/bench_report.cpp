#include "voxprm/scene/bench_report.h"

#include <nlohmann/json.hpp>

#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/scene/html_text.h"
#include "voxprm/scene/report_bundle.h"

namespace voxprm {

bool benchReportAvailable() { return !detail::reportBundle().empty(); }

std::string benchReportPage(const std::string& data_json) {
  if (!benchReportAvailable())
    throw InputError("voxprm was built without the bench report (npm not found at build time)");
  const nlohmann::json data = nlohmann::json::parse(data_json, nullptr, /*allow_exceptions=*/false);
  bool ok = data.is_object() && data.contains("title") && data["title"].is_string();
  for (const char* key : {"problems", "configs", "runs", "summary"})
    ok = ok && data.contains(key) && data[key].is_array();
  if (!ok)
    throw InputError(
        "bench report data: not a JSON object with a title and problems, configs, runs and "
        "summary arrays");
  return detail::htmlPage(data["title"].get<std::string>() + " - voxprm", "voxprm-bench", data_json,
                          detail::reportBundle());
}

void writeBenchReport(const std::filesystem::path& file, const std::string& data_json) {
  writeFileAtomic(file, benchReportPage(data_json));
}

}  // namespace voxprm
