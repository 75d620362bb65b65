// voxprm bench: the head-to-head benchmark. For each problem, in one process and interleaved
// run by run (so that machine noise hits every configuration alike): OMPL's PRM with OMPL's
// samplers and with voxprm's voxel sampler, and voxprm's PRM with each of voxprm's samplers.
// Same FCL checker, same motion resolution, fixed seeds, each cfg's own time limit (or
// --time-limit). voxprm's preprocessing (voxel map) is part of its time. Every solved path is
// re-checked at 10x finer resolution. Writes CSV (one row per run), a Markdown summary and a
// PNG plot of time to solve.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "command.h"
#include "output_paths.h"
#include "planner_options.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/core/names.h"
#include "voxprm/core/progress.h"
#include "voxprm/core/stats.h"
#include "voxprm/core/timer.h"
#include "voxprm/planning/planner.h"
#include "voxprm/problem/problem.h"
#include "voxprm/sampling/sampler_registry.h"
#include "voxprm/viz/plot.h"
#ifdef VOXPRM_HAVE_OMPL
#include "voxprm/ompl/ompl_adapter.h"
#endif

namespace voxprm::cli {
namespace {

struct BenchOptions {
  std::vector<std::string> cfgs;
  int runs{10};
  std::optional<double> time_limit;  // absent: each cfg's own
  std::uint64_t seed{1};
  unsigned threads{2};
  double rotation_weight{0.0};  // voxprm's PRM: PlannerConfig::neighbor_rotation_weight
  std::vector<std::string> ours{"uniform",  "gaussian", "bridge",      "obstacle",
                                "maxclear", "medial",   "medial-band", "voxel"};
  std::vector<std::string> ompl{"uniform", "gaussian", "obstacle", "bridge", "voxel"};
  bool no_ompl{false};
  std::string out_dir{"bench-out"};
};

// A CSV field (RFC 4180): quoted, with its quotes doubled, when it holds a comma, a quote or a
// line break, as a sampler's settings do ("voxel:uniform=0.5,gaussian=0.25").
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q.push_back('"');
    q.push_back(c);
  }
  q.push_back('"');
  return q;
}

struct Config {
  std::string planner;  // "voxprm-prm" or "ompl-prm"
  std::string sampler;
};

struct Run {
  std::string problem;
  Config config;
  int run{0};
  std::uint64_t seed{0};
  bool solved{false};
  double time_s{0};
  double preprocess_s{0};
  std::uint64_t collision_checks{0};
  std::uint64_t fcl_calls{0};
  std::uint64_t certified_states{0}, certified_motions{0}, triangle_checks{0}, skipped_states{0};
  std::size_t vertices{0}, edges{0};
  double path_length{0};
  std::size_t path_states{0};
  bool fine_ok{true};  // solved path passes the 10x finer re-check (true when unsolved)
};

bool fineCheck(const CollisionChecker& checker, const std::vector<Pose>& path) {
  if (path.empty()) return false;
  for (const Pose& x : path)
    if (!checker.isValid(x)) return false;
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    if (!checker.checkMotion(path[i], path[i + 1], 0.1)) return false;
  return true;
}

Run runOurs(const Problem& pb, const MeshChecker& checker, const std::string& sampler, double limit,
            std::uint64_t seed, unsigned threads, double rotation_weight) {
  Run r;
  const CheckCounters before = checker.counters();
  Stopwatch watch;
  const SamplerContext ctx{checker, pb.robot, pb.world, threads, {pb.start.p, pb.goal.p}};
  const PreparedSampler prepared = prepareSampler(sampler, ctx);
  const BoundSampler bound(prepared, checker);
  r.preprocess_s = watch.seconds();
  PlannerConfig pc;
  pc.threads = threads;
  pc.seed = seed;
  pc.neighbor_rotation_weight = rotation_weight;
  auto planner = makePlanner(
      "prm",
      PlanningContext{&bound.checker(), pb.start, pb.goal, bound.allocator(), r.preprocess_s}, pc);
  const PlanResult res = planner->solve(Deadline(limit - r.preprocess_s));
  r.time_s = watch.seconds();
  r.solved = res.solved();
  const CheckCounters counts = bound.checker().counters() - before;
  r.collision_checks = counts.state_checks;
  r.fcl_calls = counts.fcl_calls;
  r.vertices = res.stats.roadmap_vertices;
  r.edges = res.stats.roadmap_edges;
  r.path_length = res.stats.path_length;
  r.path_states = res.path.size();
  r.certified_states = counts.certified_states;
  r.certified_motions = counts.certified_motions;
  r.triangle_checks = counts.triangle_checks;
  r.skipped_states = counts.skipped_states;
  // The re-check is FCL's alone, as for OMPL's paths.
  if (r.solved) r.fine_ok = fineCheck(checker, res.path);
  return r;
}

#ifdef VOXPRM_HAVE_OMPL
Run runOmpl(const Problem& pb, const MeshChecker& checker, const std::string& sampler, double limit,
            std::uint64_t seed, unsigned threads) {
  Run r;
  const CheckCounters before = checker.counters();
  std::shared_ptr<const VoxelGuide> guide;
  Stopwatch watch;
  if (sampler == "voxel") {
    VoxelSamplerConfig vc = VoxelSamplerConfig::forMode(VoxelSamplerMode::kVoxel);
    vc.threads = threads;
    vc.free_seeds_world = {pb.start.p, pb.goal.p};
    guide = VoxelGuide::build(pb.world, pb.robot, checker.space().bounds(), vc);
  }
  r.preprocess_s = watch.seconds();
  const OmplRun o =
      runOmplPrm(checker, pb.start, pb.goal, sampler, limit - r.preprocess_s, seed, guide);
  r.time_s = watch.seconds();
  r.solved = o.solved;
  const CheckCounters counts = checker.counters() - before;
  r.collision_checks = counts.state_checks;
  r.fcl_calls = counts.fcl_calls;
  r.vertices = o.roadmap_vertices;
  r.edges = o.roadmap_edges;
  r.path_length = o.path_length;
  r.path_states = o.path.size();
  if (r.solved) r.fine_ok = fineCheck(checker, o.path);
  return r;
}
#endif

std::string fmt(double v, int prec = 3) {
  if (std::isnan(v)) return "-";
  std::ostringstream s;
  s << std::setprecision(prec) << v;
  return s.str();
}

int runBench(const BenchOptions& o) {
  if (o.runs < 1) throw InputError("--runs: must be at least 1, got " + std::to_string(o.runs));
  if (o.threads == 0) throw InputError("--threads: must be at least 1, got 0");
  requireRotationWeight(o.rotation_weight);
  if (o.time_limit && (!(*o.time_limit > 0) || !std::isfinite(*o.time_limit)))
    throw InputError("--time-limit: must be positive, got " + fmt(*o.time_limit));
  requireOutputFolder("--out-dir", o.out_dir);
  for (const auto& s : o.ours)
    requireKnown("sampler", s.substr(0, s.find(':')), samplerNames(), "--ours: ");
  std::vector<Config> configs;
#ifdef VOXPRM_HAVE_OMPL
  for (const auto& s : o.no_ompl ? std::vector<std::string>{} : o.ompl) {
    requireKnown("OMPL sampler", s, omplSamplerNames(), "--ompl: ");
    configs.push_back({"ompl-prm", s});
  }
#else
  if (!o.no_ompl)
    throw InputError(
        "voxprm was built without OMPL: install libompl-dev and rebuild, or pass --no-ompl");
#endif
  for (const auto& s : o.ours) configs.push_back({"voxprm-prm", s});

  std::vector<Problem> problems;
  for (const auto& c : o.cfgs) problems.push_back(loadProblem(c));
  std::filesystem::create_directories(o.out_dir);

  std::vector<Run> runs;
  const std::size_t total = problems.size() * static_cast<std::size_t>(o.runs) * configs.size();
  Progress progress("benchmark runs", total, !quiet());
  for (const auto& pb : problems) {
    const double limit =
        o.time_limit ? *o.time_limit : (pb.time_limit_s > 0 ? pb.time_limit_s : 60);
    const MeshChecker checker(pb.robot, pb.world, Se3Space(pb.bounds));
    for (int run = 0; run < o.runs; ++run) {
      const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(run);
      for (const auto& c : configs) {
        Run r;
#ifdef VOXPRM_HAVE_OMPL
        if (c.planner == "ompl-prm")
          r = runOmpl(pb, checker, c.sampler, limit, seed, o.threads);
        else
#endif
          r = runOurs(pb, checker, c.sampler, limit, seed, o.threads, o.rotation_weight);
        r.problem = pb.name;
        r.config = c;
        r.run = run;
        r.seed = seed;
        runs.push_back(r);
        progress.add();
      }
    }
  }
  progress.finish();

  // CSV, one row per run.
  std::ostringstream csv;
  csv << "problem,planner,sampler,run,seed,solved,time_s,preprocess_s,collision_checks,fcl_calls,"
         "certified_states,certified_motions,triangle_checks,skipped_states,roadmap_vertices,"
         "roadmap_edges,path_length,path_states,fine_recheck_ok\n";
  for (const auto& r : runs)
    csv << csvField(r.problem) << ',' << csvField(r.config.planner) << ','
        << csvField(r.config.sampler) << ',' << r.run << ',' << r.seed << ',' << r.solved << ','
        << std::setprecision(6) << r.time_s << ',' << r.preprocess_s << ',' << r.collision_checks
        << ',' << r.fcl_calls << ',' << r.certified_states << ',' << r.certified_motions << ','
        << r.triangle_checks << ',' << r.skipped_states << ',' << r.vertices << ',' << r.edges
        << ',' << r.path_length << ',' << r.path_states << ','
        << (r.solved ? (r.fine_ok ? "1" : "0") : "") << '\n';
  writeFileAtomic(std::filesystem::path(o.out_dir) / "runs.csv", csv.str());

  // Summary per (problem, planner, sampler). Unsolved runs count at the time limit in the
  // time quantiles (so a median below the limit means at least half the runs solved).
  std::ostringstream md;
  md << "| problem | planner | sampler | solved | time median [q1, q3] (s) | collision checks | "
        "FCL calls | roadmap vertices | path length | fine re-check failures |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<BoxPlotGroup> plot;
  for (const auto& pb : problems) {
    for (const auto& c : configs) {
      std::vector<double> t, checks, fcl, verts, len;
      int solved = 0, fine_fail = 0, n = 0;
      for (const auto& r : runs) {
        if (r.problem != pb.name || r.config.planner != c.planner || r.config.sampler != c.sampler)
          continue;
        ++n;
        t.push_back(r.time_s);
        checks.push_back(static_cast<double>(r.collision_checks));
        fcl.push_back(static_cast<double>(r.fcl_calls));
        verts.push_back(static_cast<double>(r.vertices));
        if (r.solved) {
          ++solved;
          len.push_back(r.path_length);
          if (!r.fine_ok) ++fine_fail;
        }
      }
      md << "| " << pb.name << " | " << c.planner << " | " << c.sampler << " | " << solved << "/"
         << n << " | " << fmt(quantile(t, 0.5)) << " [" << fmt(quantile(t, 0.25)) << ", "
         << fmt(quantile(t, 0.75)) << "] | " << fmt(quantile(checks, 0.5), 6) << " | "
         << fmt(quantile(fcl, 0.5), 6) << " | " << fmt(quantile(verts, 0.5), 6) << " | "
         << fmt(quantile(len, 0.5), 4) << " | " << fine_fail << " |\n";
      plot.push_back({pb.name, c.planner + " " + c.sampler, t});
    }
  }
  writeFileAtomic(std::filesystem::path(o.out_dir) / "summary.md", md.str());
  writeBoxPlotPng(std::filesystem::path(o.out_dir) / "time_to_solve.png", plot,
                  "time to solve (s, log scale; unsolved runs at the time limit)");
  std::cout << md.str() << "\nwrote " << o.out_dir << "/runs.csv, summary.md, time_to_solve.png\n";
  return kExitSolved;
}

const Registrar reg(
    "bench", "Head-to-head benchmark: voxprm's PRM and OMPL's PRM across samplers", 50,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<BenchOptions>();
      sub.add_option("problems", o->cfgs, "OMPL.app .cfg files")->required();
      sub.add_option("--runs", o->runs, "Runs per configuration")->capture_default_str();
      sub.add_option("--time-limit", o->time_limit, "Seconds per run (default: each cfg's own)");
      sub.add_option("--seed", o->seed, "Seed of the first run (run i uses seed + i)")
          ->capture_default_str();
      sub.add_option("--threads", o->threads, "Threads for voxprm's planner")
          ->capture_default_str();
      sub.add_option(
          "--ours", o->ours,
          "voxprm samplers to run (space-separated; voxel settings as voxel:uniform=0.3,band=4)");
      addRotationWeightOption(sub, o->rotation_weight);
      sub.add_option("--ompl", o->ompl, "OMPL samplers to run with OMPL's PRM (space-separated)");
      sub.add_flag("--no-ompl", o->no_ompl, "Run only voxprm's planner");
      sub.add_option("--out-dir", o->out_dir, "Where to write runs.csv, summary.md, the plot")
          ->capture_default_str();
      return [o] { return runBench(*o); };
    });

}  // namespace
}  // namespace voxprm::cli
