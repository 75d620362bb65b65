// voxprm query: answers start/goal queries on a saved roadmap (.vxr): connect, A*, shortcut,
// re-validate at the fine resolution; with --grow, grows the roadmap when a query needs it and
// saves the file again.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "command.h"
#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/core/stats.h"
#include "voxprm/core/timer.h"
#include "voxprm/problem/problem.h"
#include "voxprm/problem/roadmap_file.h"

namespace voxprm::cli {
namespace {

constexpr double kDefaultQueryTimeS = 10.0;
constexpr double kUnitTolerance = 1e-3;

struct QueryOptions {
  std::string file;
  std::string cfg;
  std::vector<double> start;
  std::vector<double> goal;
  std::string queries;
  std::string out;
  double time_limit_s{kDefaultQueryTimeS};
  bool grow{false};
  unsigned threads{2};
  bool json{false};
};

/// x y z qx qy qz qw -> a pose; `where` names the source in messages.
Pose poseFrom(const double* v, const std::string& where) {
  for (int i = 0; i < 7; ++i)
    if (!std::isfinite(v[i])) throw InputError(where + ": values must be finite numbers");
  const Quat q(v[6], v[3], v[4], v[5]);
  const double norm = q.norm();
  if (!(std::abs(norm - 1.0) <= kUnitTolerance)) {
    std::ostringstream m;
    m << where << ": quaternion (qx qy qz qw) must have unit length, got norm " << norm;
    throw InputError(m.str());
  }
  return Pose{Vec3(v[0], v[1], v[2]), q.normalized()};
}

struct Query {
  Pose start, goal;
  int line{0};  // in the --queries file (0 for --start/--goal)
};

std::vector<Query> readQueries(const std::string& file) {
  const std::string text = readFile(file, "queries file");
  std::vector<Query> out;
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream fields(line);
    std::vector<double> v;
    std::string token;
    while (fields >> token) {
      double x = 0;
      std::size_t used = 0;
      try {
        x = std::stod(token, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != token.size())
        throw InputError(file + ":" + std::to_string(n) + ": '" + token + "' is not a number");
      v.push_back(x);
    }
    if (v.empty()) continue;
    const std::string where = file + ":" + std::to_string(n);
    if (v.size() != 14)
      throw InputError(where +
                       ": expected 14 numbers (start x y z qx qy qz qw, goal x y z qx "
                       "qy qz qw), got " +
                       std::to_string(v.size()));
    out.push_back(
        {poseFrom(v.data(), where + " start"), poseFrom(v.data() + 7, where + " goal"), n});
  }
  if (out.empty())
    throw InputError(file + ": no queries (one start/goal pair of 14 numbers a line)");
  return out;
}

int runQuery(const QueryOptions& o) {
  if (!(o.time_limit_s > 0.0 && std::isfinite(o.time_limit_s))) {
    std::ostringstream m;
    m << "--time-limit: must be a positive number of seconds, got " << o.time_limit_s;
    throw InputError(m.str());
  }
  if (o.threads == 0) throw InputError("--threads: must be at least 1, got 0");
  const bool single = !o.start.empty() || !o.goal.empty();
  if (single && !o.queries.empty())
    throw InputError("--queries: give either --start and --goal or --queries, not both");
  if (!single && o.queries.empty())
    throw InputError("no query: give --start and --goal (7 numbers each) or --queries FILE");
  if (single && (o.start.size() != 7 || o.goal.size() != 7))
    throw InputError("--start and --goal: both are needed, 7 numbers each (x y z qx qy qz qw)");

  std::vector<Query> queries;
  if (single)
    queries.push_back({poseFrom(o.start.data(), "--start"), poseFrom(o.goal.data(), "--goal"), 0});
  else
    queries = readQueries(o.queries);

  const Stopwatch loading;
  RoadmapFile contents = readRoadmapFile(o.file);
  const std::string cfg = !o.cfg.empty() ? o.cfg : contents.cfg_path;
  if (cfg.empty())
    throw InputError(o.file + ": no problem cfg stored in the roadmap file; give --cfg");
  const Problem pb = loadProblem(cfg);
  ProblemRoadmap roadmap(pb, std::move(contents), o.file, o.threads);
  const double load_s = loading.seconds();
  RoadmapPlanner& planner = roadmap.planner();
  const std::uint64_t samples_before = planner.samplesDrawn();

  if (!o.out.empty() && !single) std::filesystem::create_directories(o.out);
  std::vector<QueryResult> results;
  std::vector<std::string> outs;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    QueryResult r =
        planner.query(queries[i].start, queries[i].goal, Deadline(o.time_limit_s), o.grow);
    if (single && (r.status == QueryStatus::kInvalidStart || r.status == QueryStatus::kInvalidGoal))
      throw InputError((r.status == QueryStatus::kInvalidStart ? "--start: " : "--goal: ") +
                       r.message);
    std::string out;
    if (r.solved() && !o.out.empty()) {
      out = single ? o.out
                   : (std::filesystem::path(o.out) / ("query_" + std::to_string(i + 1) + ".path"))
                         .string();
      writePath(out, r.path);
    }
    outs.push_back(out);
    results.push_back(std::move(r));
  }
  const bool grew = planner.samplesDrawn() != samples_before;
  double save_s = 0.0;
  if (grew) {
    const Stopwatch saving;
    roadmap.save(o.file);
    save_s = saving.seconds();
  }

  std::size_t solved = 0;
  std::vector<double> times_ms;
  for (const auto& r : results) {
    solved += r.solved() ? 1 : 0;
    times_ms.push_back(1e3 * r.stats.total_s);
  }
  const double median_ms = quantile(times_ms, 0.5), p90_ms = quantile(times_ms, 0.9);

  if (o.json) {
    nlohmann::json j;
    j["roadmap"] = o.file;
    j["cfg"] = cfg;
    j["problem"] = pb.name;
    j["load_s"] = load_s;
    j["vertices"] = planner.roadmap().vertexCount();
    j["edges"] = planner.roadmap().edgeCount();
    j["grew"] = grew;
    j["save_s"] = save_s;
    j["solved"] = solved;
    j["unsolved"] = results.size() - solved;
    j["median_ms"] = median_ms;
    j["p90_ms"] = p90_ms;
    nlohmann::json list = nlohmann::json::array();
    for (std::size_t i = 0; i < results.size(); ++i) {
      const QueryResult& r = results[i];
      nlohmann::json q;
      q["index"] = i + 1;
      if (queries[i].line > 0) q["line"] = queries[i].line;
      q["status"] = std::string(toString(r.status));
      if (!r.message.empty()) q["message"] = r.message;
      q["time_s"] = r.stats.total_s;
      q["connect_s"] = r.stats.connect_s;
      q["search_s"] = r.stats.search_s;
      q["grow_s"] = r.stats.grow_s;
      q["batches_added"] = r.stats.batches_added;
      q["path_states"] = r.path.size();
      q["path_length"] = r.stats.path_length;
      q["out"] = outs[i].empty() ? nlohmann::json(nullptr) : nlohmann::json(outs[i]);
      list.push_back(q);
    }
    j["queries"] = list;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << std::fixed << std::setprecision(3);
    std::cout << o.file << ": " << planner.roadmap().vertexCount() << " vertices, "
              << planner.roadmap().edgeCount() << " edges (" << pb.name << ", loaded in " << load_s
              << " s)\n";
    for (std::size_t i = 0; i < results.size(); ++i) {
      const QueryResult& r = results[i];
      std::cout << "query " << i + 1;
      if (queries[i].line > 0) std::cout << " (line " << queries[i].line << ")";
      std::cout << ": " << toString(r.status);
      if (!r.message.empty()) std::cout << " (" << r.message << ")";
      std::cout << " in " << 1e3 * r.stats.total_s << " ms";
      if (r.solved())
        std::cout << ", path " << r.path.size() << " states, length " << r.stats.path_length;
      if (r.stats.batches_added > 0) std::cout << ", grew " << r.stats.batches_added << " batches";
      if (!outs[i].empty()) std::cout << ", written to " << outs[i];
      std::cout << "\n";
    }
    std::cout << solved << " of " << results.size() << " solved; median " << median_ms
              << " ms, p90 " << p90_ms << " ms\n";
    if (grew)
      std::cout << "roadmap grew to " << planner.roadmap().vertexCount() << " vertices; saved to "
                << o.file << "\n";
  }
  return solved == results.size() ? kExitSolved : kExitNoSolution;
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
      sub.add_option("--time-limit", o->time_limit_s, "seconds per query")->capture_default_str();
      sub.add_flag("--grow", o->grow,
                   "grow the roadmap when a query needs it, then save the file again");
      sub.add_option("--threads", o->threads, "edge-check and sampling threads")
          ->capture_default_str();
      sub.add_flag("--json", o->json, "print one JSON object");
      sub.footer(
          "Exit status: 0 every query solved, 1 some unsolved (disconnected, timeout, or an "
          "invalid pose in a --queries file), 2 bad input (an invalid --start/--goal too).");
      return [o] { return runQuery(*o); };
    });

}  // namespace
}  // namespace voxprm::cli
