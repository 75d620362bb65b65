#pragma once
// The benchmark's report: one self-contained HTML page (Chart.js and its box plot plug-in,
// bundled into the voxprm binary at build time) that draws, per problem, the time to solve of
// each configuration as box plots on a log axis with the unsolved runs marked at the time limit,
// the share of runs solved, and the path length of the solved runs. The page loads nothing from
// the network (its Content-Security-Policy forbids it).
#include <filesystem>
#include <string>

namespace voxprm {

/// True when this voxprm was built with the report bundle (node and npm found at build time).
[[nodiscard]] bool benchReportAvailable();

/// The page as text, with `data_json` in `<script id="voxprm-bench" type="application/json">`:
///   { "title": text, "version": text,
///     "problems": [{ "name", "time_limit_s" }],
///     "configs":  [{ "label", "planner", "sampler", "threads",
///                    "family": "ompl" | "ompl-voxel" | "voxprm" }],
///     "runs":     [{ "problem", "config" (index into configs), "run", "solved", "time_s",
///                    "time_limit_s", "path_length" (null when unsolved), "status" }],
///     "summary":  [{ "problem", "config", "runs", "solved",
///                    "time_s": { "min", "q1", "median", "q3", "max", "values" },
///                    "path_length": the same over the solved runs, or null }] }
/// In the page, `window.voxprmReport` exposes { ready, charts: [{ id, problem, kind ("time",
/// "solved", "length"), type, datasets }], error } for scripts and tests.
/// @throws InputError "voxprm was built without the bench report (npm not found at build time)"
///         when benchReportAvailable() is false, or when `data_json` is not such an object
///         (problems, configs, runs and summary arrays, a title string).
[[nodiscard]] std::string benchReportPage(const std::string& data_json);

/// Writes benchReportPage atomically. @throws as benchReportPage, or OutputError when the file
/// cannot be written.
void writeBenchReport(const std::filesystem::path& file, const std::string& data_json);

}  // namespace voxprm
