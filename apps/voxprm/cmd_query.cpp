// voxprm query: answers start/goal queries on a saved roadmap (.vxr): connect, A*, shortcut,
// re-validate at the fine resolution; with --grow, grows the roadmap when a query needs it and
// saves the file again.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "command.h"
#include "output_paths.h"
#include "planner_options.h"
#include "report_fields.h"
#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/core/stats.h"
#include "voxprm/core/timer.h"
#include "voxprm/planning/stats_fields.h"
#include "voxprm/problem/problem.h"
#include "voxprm/problem/queries_file.h"
#include "voxprm/problem/roadmap_file.h"

namespace voxprm::cli {
namespace {

constexpr double kDefaultQueryTimeS = 10.0;

struct QueryOptions {
  std::string file;
  std::string cfg;
  std::vector<double> start;
  std::vector<double> goal;
  std::string queries;
  std::string out;
  double time_limit_s{kDefaultQueryTimeS};
  bool grow{false};
  std::int64_t threads{2};  // as std::int64_t (planner_options.h)
  bool json{false};
};

/// What query did.
struct QueryReport {
  std::string roadmap{}, cfg{};
  std::string problem{};  // the problem's name
  double load_s{0.0}, save_s{0.0};
  double landmarks_s{0.0};  // of load_s: the graph search's landmark distances
  std::size_t roadmap_vertices{0}, roadmap_edges{0};  // after the queries
  bool grew{false};                                   // and was saved again
  struct Answer {
    std::size_t line{0};  // in the --queries file (0 for --start/--goal)
    QueryResult result{};
    std::string out{};  // the path file written; empty when none was
  };
  std::vector<Answer> answers{};
  std::size_t solved{0};
  double median_ms{0.0}, p90_ms{0.0};
};

std::vector<PoseQuery> queriesOf(const QueryOptions& o) {
  requireTimeLimit("--time-limit", o.time_limit_s);
  requireThreadCount("--threads", o.threads);
  const bool single = !o.start.empty() || !o.goal.empty();
  if (single && !o.queries.empty())
    throw InputError("--queries: give either --start and --goal or --queries, not both");
  if (!single && o.queries.empty())
    throw InputError("no query: give --start and --goal (7 numbers each) or --queries FILE");
  if (single && (o.start.size() != 7 || o.goal.size() != 7))
    throw InputError("--start and --goal: both are needed, 7 numbers each (x y z qx qy qz qw)");
  if (single)
    requireOutputFile("--out", o.out);
  else
    requireOutputFolder("--out", o.out);
  // Saved again when it grows (a missing file is reported when it is read).
  if (o.grow && std::filesystem::exists(o.file)) requireOutputFile("--grow", o.file);
  if (!single) return readQueries(o.queries);
  return {{poseFromNumbers(std::span<const double, 7>(o.start.data(), 7), "--start"),
           poseFromNumbers(std::span<const double, 7>(o.goal.data(), 7), "--goal"), 0}};
}

/// Answers the queries, writes their paths and, when the roadmap grew, the roadmap file.
QueryReport computeQuery(const QueryOptions& o) {
  const std::vector<PoseQuery> queries = queriesOf(o);
  const bool single = o.queries.empty();

  const Stopwatch loading;
  RoadmapFile contents = readRoadmapFile(o.file);
  QueryReport report{.roadmap = o.file, .cfg = !o.cfg.empty() ? o.cfg : contents.cfg_path};
  if (report.cfg.empty())
    throw InputError(o.file + ": no problem cfg stored in the roadmap file; give --cfg");
  const Problem pb = loadProblem(report.cfg);
  report.problem = pb.name;
  ProblemRoadmap roadmap(pb, std::move(contents), o.file, static_cast<unsigned>(o.threads));
  RoadmapPlanner& planner = roadmap.planner();
  {
    const Stopwatch preparing;
    planner.prepareQueries();  // landmark distances for the graph search
    report.landmarks_s = preparing.seconds();
  }
  report.load_s = loading.seconds();
  const std::uint64_t samples_before = planner.samplesDrawn();

  std::optional<OutputFolder> folder;
  if (!o.out.empty() && !single) folder.emplace("--out", o.out);
  for (std::size_t i = 0; i < queries.size(); ++i) {
    QueryReport::Answer a{.line = queries[i].line,
                          .result = planner.query(queries[i].start, queries[i].goal,
                                                  Deadline(o.time_limit_s), o.grow)};
    const QueryResult& r = a.result;
    if (single && (r.status == QueryStatus::kInvalidStart || r.status == QueryStatus::kInvalidGoal))
      throw InputError((r.status == QueryStatus::kInvalidStart ? "--start: " : "--goal: ") +
                       r.message);
    if (r.solved() && !o.out.empty()) {
      a.out = single ? o.out
                     : (std::filesystem::path(o.out) / ("query_" + std::to_string(i + 1) + ".path"))
                           .string();
      writeOutput("--out", [&] { writePath(a.out, r.path); });
    }
    report.answers.push_back(std::move(a));
  }
  report.grew = planner.samplesDrawn() != samples_before;
  if (report.grew) {
    const Stopwatch saving;
    writeOutput("--grow", [&] { roadmap.save(o.file); });
    report.save_s = saving.seconds();
  }
  report.roadmap_vertices = planner.roadmap().vertexCount();
  report.roadmap_edges = planner.roadmap().edgeCount();

  std::vector<double> times_ms;
  for (const auto& a : report.answers) {
    report.solved += a.result.solved() ? 1 : 0;
    times_ms.push_back(1e3 * a.result.stats.total_s);
  }
  report.median_ms = quantile(times_ms, 0.5);
  report.p90_ms = quantile(times_ms, 0.9);
  return report;
}

void printJson(const QueryReport& report) {
  nlohmann::json j;
  j["roadmap"] = report.roadmap;
  j["cfg"] = report.cfg;
  j["problem"] = report.problem;
  j["load_s"] = report.load_s;
  j["landmarks_s"] = report.landmarks_s;
  j["roadmap_vertices"] = report.roadmap_vertices;
  j["roadmap_edges"] = report.roadmap_edges;
  putRoadmapAliases(j);
  j["grew"] = report.grew;
  j["save_s"] = report.save_s;
  j["solved"] = report.solved;
  j["unsolved"] = report.answers.size() - report.solved;
  j["median_ms"] = report.median_ms;
  j["p90_ms"] = report.p90_ms;
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < report.answers.size(); ++i) {
    const QueryReport::Answer& a = report.answers[i];
    nlohmann::json q;
    q["index"] = i + 1;
    if (a.line > 0) q["line"] = a.line;
    q["status"] = std::string(toString(a.result.status));
    if (!a.result.message.empty()) q["message"] = a.result.message;
    putFields(q, a.result.stats);
    putAlias(q, "time_s", "total_s");
    q["out"] = a.out.empty() ? nlohmann::json(nullptr) : nlohmann::json(a.out);
    list.push_back(q);
  }
  j["queries"] = list;
  std::cout << j.dump() << "\n";
}

void printText(const QueryReport& report) {
  std::cout << std::fixed << std::setprecision(3);
  std::cout << report.roadmap << ": " << report.roadmap_vertices << " vertices, "
            << report.roadmap_edges << " edges (" << report.problem << ", loaded in "
            << report.load_s << " s)\n";
  for (std::size_t i = 0; i < report.answers.size(); ++i) {
    const QueryReport::Answer& a = report.answers[i];
    const QueryResult& r = a.result;
    std::cout << "query " << i + 1;
    if (a.line > 0) std::cout << " (line " << a.line << ")";
    std::cout << ": " << toString(r.status);
    if (!r.message.empty()) std::cout << " (" << r.message << ")";
    std::cout << " in " << 1e3 * r.stats.total_s << " ms";
    if (r.solved())
      std::cout << ", path " << r.path.size() << " states, length " << r.stats.path_length;
    if (r.stats.batches_added > 0) std::cout << ", grew " << r.stats.batches_added << " batches";
    if (!a.out.empty()) std::cout << ", written to " << a.out;
    std::cout << "\n";
  }
  std::cout << report.solved << " of " << report.answers.size() << " solved; median "
            << report.median_ms << " ms, p90 " << report.p90_ms << " ms\n";
  if (report.grew)
    std::cout << "roadmap grew to " << report.roadmap_vertices << " vertices; saved to "
              << report.roadmap << "\n";
}

int runQuery(const QueryOptions& o) {
  const QueryReport r = computeQuery(o);
  printReport(r, o.json);
  return r.solved == r.answers.size() ? kExitSolved : kExitNoSolution;
}

const Registrar reg(
    "query", "Answer start/goal queries on a saved roadmap (.vxr)", 26,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<QueryOptions>();
      sub.add_option("roadmap", o->file, "roadmap file (.vxr) from `voxprm roadmap build`")
          ->required();
      sub.add_option("--cfg", o->cfg,
                     "the problem (.cfg) the roadmap was built for (default: the path stored in "
                     "the file); refused when its meshes, volume or resolution differ");
      sub.add_option("--start", o->start, "start pose: x y z qx qy qz qw")->expected(7);
      sub.add_option("--goal", o->goal, "goal pose: x y z qx qy qz qw")->expected(7);
      sub.add_option("--queries", o->queries,
                     "file of queries: one start/goal pair a line (14 numbers), # comments");
      sub.add_option("--out", o->out,
                     "write the path here (one query) or query_<n>.path into this folder");
      sub.add_option("--time-limit", o->time_limit_s, timeLimitHelp("seconds per query"))
          ->capture_default_str();
      sub.add_flag("--grow", o->grow,
                   "grow the roadmap when a query needs it, then save the file again");
      sub.add_option("--threads", o->threads, threadsHelp("edge-check and sampling threads"))
          ->capture_default_str();
      sub.add_flag("--json", o->json, "print one JSON object");
      sub.footer(
          "Exit status: 0 every query solved, 1 some unsolved (disconnected, timeout, or an "
          "invalid pose in a --queries file), 2 bad input (an invalid --start/--goal too).");
      return [o] { return runQuery(*o); };
    });

}  // namespace
}  // namespace voxprm::cli
