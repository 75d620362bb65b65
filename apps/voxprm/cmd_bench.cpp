// voxprm bench: the head-to-head benchmark. For each problem, in one process and interleaved
// run by run (so that machine noise hits every configuration alike): OMPL's PRM with OMPL's
// samplers and with voxprm's voxel sampler, and voxprm's PRM with each of voxprm's samplers.
// Same FCL checker, same motion resolution, fixed seeds, each cfg's own time limit (or
// --time-limit). voxprm's preprocessing (voxel map) is part of its time. Every solved path is
// re-checked at 10x finer resolution. Writes CSV (one row per run), a Markdown summary and a
// PNG plot of time to solve.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string_view>

#include "command.h"
#include "output_paths.h"
#include "planner_options.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/checks.h"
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
  std::int64_t runs{10};             // integers as std::int64_t (planner_options.h)
  std::optional<double> time_limit;  // absent: each cfg's own
  std::string seed{"1"};             // parseSeed
  std::int64_t threads{2};
  double rotation_weight{0.0};  // voxprm's PRM: PlannerConfig::neighbor_rotation_weight
  std::vector<std::string> ours{"uniform",  "gaussian", "bridge",      "obstacle",
                                "maxclear", "medial",   "medial-band", "voxel"};
  std::vector<std::string> ompl{"uniform", "gaussian", "obstacle", "bridge", "voxel"};
  bool no_ompl{false};
  std::string out_dir{"bench-out"};
  bool json{false};
};

// What the seed does on OMPL's side (ompl_adapter.cpp's seedOmplOnce and OmplVoxelSampler).
constexpr const char* kOmplSeedHelp =
    "\nSeeds: voxprm's planner and samplers use all 64 bits of each run's seed. OMPL's RNG takes "
    "32: before the first OMPL run of the process, ompl::RNG::setSeed(seed mod 2^32) is called "
    "once with --seed (OMPL makes 0 a 1); every OMPL run then draws from that one stream, so "
    "OMPL's runs repeat as a whole (same --seed, problems, runs and samplers), not run by run. "
    "The voxel sampler under OMPL draws from voxprm's generator, seeded with the run's 64-bit "
    "seed.\n";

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
  /// The checker's counts over the run (the sampler's preparation and the solve).
  CheckCounters checks;
  /// voxprm's planner's; an OMPL run fills the kOmplFields.
  PlanStats stats;
  bool fine_ok{true};  // solved path passes the 10x finer re-check (true when unsolved)
};

/// The PlanStats fields an OMPL run measures; its other PlanStats columns are left empty.
constexpr std::array<std::string_view, 5> kOmplFields = {
    "preprocess_s", "roadmap_vertices", "roadmap_edges", "path_length", "path_states"};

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
  const CheckCounters checks0 = checker.counters();
  Stopwatch watch;
  const SamplerContext ctx{checker, pb.robot, pb.world, threads, {pb.start.p, pb.goal.p}};
  const PreparedSampler prepared = prepareSampler(sampler, ctx);
  const BoundSampler bound(prepared, checker);
  const double preprocess_s = watch.seconds();
  PlannerConfig pc;
  pc.threads = threads;
  pc.seed = seed;
  pc.neighbor_rotation_weight = rotation_weight;
  auto planner = makePlanner(
      "prm", PlanningContext{&bound.checker(), pb.start, pb.goal, bound.allocator(), preprocess_s},
      pc);
  const PlanResult res = planner->solve(Deadline(limit - preprocess_s));
  r.time_s = watch.seconds();
  r.solved = res.solved();
  r.checks = bound.checker().counters() - checks0;
  r.stats = res.stats;
  // The re-check is FCL's alone, as for OMPL's paths.
  if (r.solved) r.fine_ok = fineCheck(checker, res.path);
  return r;
}

#ifdef VOXPRM_HAVE_OMPL
Run runOmpl(const Problem& pb, const MeshChecker& checker, const std::string& sampler, double limit,
            std::uint64_t seed, unsigned threads) {
  Run r;
  const CheckCounters checks0 = checker.counters();
  std::shared_ptr<const VoxelGuide> guide;
  Stopwatch watch;
  if (sampler == "voxel") {
    VoxelSamplerConfig vc = VoxelSamplerConfig::forMode(VoxelSamplerMode::kVoxel);
    vc.threads = threads;
    vc.free_seeds_world = {pb.start.p, pb.goal.p};
    guide = VoxelGuide::build(pb.world, pb.robot, checker.space().bounds(), vc);
  }
  r.stats.preprocess_s = watch.seconds();
  const OmplRun o =
      runOmplPrm(checker, pb.start, pb.goal, sampler, limit - r.stats.preprocess_s, seed, guide);
  r.time_s = watch.seconds();
  r.solved = o.solved;
  r.checks = checker.counters() - checks0;
  r.stats.roadmap_vertices = o.roadmap_vertices;
  r.stats.roadmap_edges = o.roadmap_edges;
  r.stats.path_length = o.path_length;
  r.stats.path_states = o.path.size();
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

/// runs.csv: one row per run; the counters' columns come from the tables (CheckCounters',
/// PlanStats'), then collision_checks, state_checks' old name, for one release.
std::string runsCsv(const std::vector<Run>& runs) {
  std::ostringstream csv;
  csv << std::setprecision(6) << "problem,planner,sampler,run,seed,solved,time_s";
  CheckCounters::forEachField([&](const char* name, auto) { csv << ',' << name; });
  const PlanStats names;
  PlanStats::forEachField(names, [&](const char* name, const auto&) { csv << ',' << name; });
  csv << ",fine_recheck_ok,collision_checks\n";
  for (const auto& r : runs) {
    const bool ours = r.config.planner == "voxprm-prm";
    csv << csvField(r.problem) << ',' << csvField(r.config.planner) << ','
        << csvField(r.config.sampler) << ',' << r.run << ',' << r.seed << ',' << r.solved << ','
        << r.time_s;
    CheckCounters::forEachField([&](const char*, auto m) { csv << ',' << r.checks.*m; });
    PlanStats::forEachField(r.stats, [&](std::string_view name, const auto& v) {
      csv << ',';
      if (ours || std::find(kOmplFields.begin(), kOmplFields.end(), name) != kOmplFields.end())
        csv << v;
    });
    csv << ',' << (r.solved ? (r.fine_ok ? "1" : "0") : "") << ',' << r.checks.state_checks << '\n';
  }
  return csv.str();
}

/// One configuration's runs on one problem. Unsolved runs count at the time limit in the time
/// quantiles (so a median below the limit means at least half the runs solved).
struct SummaryRow {
  std::string problem{};
  Config config{};
  int runs{0}, solved{0}, fine_failures{0};
  std::vector<double> times_s{};  // every run's
  double time_q1_s{0}, time_median_s{0}, time_q3_s{0};
  double state_checks_median{0}, fcl_calls_median{0}, roadmap_vertices_median{0};
  double path_length_median{0};  // over the solved runs (NaN when none solved)
};

/// What bench did: the runs, their summary and the files written.
struct BenchReport {
  std::vector<Run> runs{};
  std::vector<SummaryRow> summary{};
  std::string out_dir{};
};

SummaryRow summarize(const std::vector<Run>& runs, const std::string& problem, const Config& c) {
  SummaryRow row{.problem = problem, .config = c};
  std::vector<double> checks, fcl, verts, len;
  for (const auto& r : runs) {
    if (r.problem != problem || r.config.planner != c.planner || r.config.sampler != c.sampler)
      continue;
    ++row.runs;
    row.times_s.push_back(r.time_s);
    checks.push_back(static_cast<double>(r.checks.state_checks));
    fcl.push_back(static_cast<double>(r.checks.fcl_calls));
    verts.push_back(static_cast<double>(r.stats.roadmap_vertices));
    if (r.solved) {
      ++row.solved;
      len.push_back(r.stats.path_length);
      if (!r.fine_ok) ++row.fine_failures;
    }
  }
  row.time_q1_s = quantile(row.times_s, 0.25);
  row.time_median_s = quantile(row.times_s, 0.5);
  row.time_q3_s = quantile(row.times_s, 0.75);
  row.state_checks_median = quantile(checks, 0.5);
  row.fcl_calls_median = quantile(fcl, 0.5);
  row.roadmap_vertices_median = quantile(verts, 0.5);
  row.path_length_median = quantile(len, 0.5);
  return row;
}

/// summary.md: a row per (problem, planner, sampler).
std::string summaryMarkdown(const std::vector<SummaryRow>& rows) {
  std::ostringstream md;
  md << "| problem | planner | sampler | solved | time median [q1, q3] (s) | collision checks | "
        "FCL calls | roadmap vertices | path length | fine re-check failures |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const SummaryRow& r : rows)
    md << "| " << r.problem << " | " << r.config.planner << " | " << r.config.sampler << " | "
       << r.solved << "/" << r.runs << " | " << fmt(r.time_median_s) << " [" << fmt(r.time_q1_s)
       << ", " << fmt(r.time_q3_s) << "] | " << fmt(r.state_checks_median, 6) << " | "
       << fmt(r.fcl_calls_median, 6) << " | " << fmt(r.roadmap_vertices_median, 6) << " | "
       << fmt(r.path_length_median, 4) << " | " << r.fine_failures << " |\n";
  return md.str();
}

std::vector<Config> configsOf(const BenchOptions& o) {
  requireInRange("--runs", o.runs, {1, INT32_MAX});
  (void)parseSeed("--seed", o.seed);
  requireThreadCount("--threads", o.threads);
  requireRotationWeight(o.rotation_weight);
  if (o.time_limit) requireTimeLimit("--time-limit", *o.time_limit);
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
  return configs;
}

/// Runs every configuration on every problem and writes runs.csv, summary.md and the plot.
BenchReport computeBench(const BenchOptions& o) {
  const std::vector<Config> configs = configsOf(o);
  const std::uint64_t first_seed = parseSeed("--seed", o.seed);
  const auto threads = static_cast<unsigned>(o.threads);
  std::vector<Problem> problems;
  for (const auto& c : o.cfgs) problems.push_back(loadProblem(c));
  const OutputFolder folder("--out-dir", o.out_dir);

  BenchReport report{.out_dir = o.out_dir};
  const std::size_t total = problems.size() * static_cast<std::size_t>(o.runs) * configs.size();
  Progress progress("benchmark runs", total, !quiet() && !o.json);
  for (const auto& pb : problems) {
    const double limit =
        o.time_limit ? *o.time_limit : (pb.time_limit_s > 0 ? pb.time_limit_s : 60);
    const MeshChecker checker(pb.robot, pb.world, Se3Space(pb.bounds));
    for (int run = 0; run < o.runs; ++run) {
      // Modulo 2^64: the seeds after 2^64 - 1 are 0, 1, ...
      const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(run);
      for (const auto& c : configs) {
        Run r;
#ifdef VOXPRM_HAVE_OMPL
        if (c.planner == "ompl-prm")
          r = runOmpl(pb, checker, c.sampler, limit, seed, threads);
        else
#endif
          r = runOurs(pb, checker, c.sampler, limit, seed, threads, o.rotation_weight);
        r.problem = pb.name;
        r.config = c;
        r.run = run;
        r.seed = seed;
        report.runs.push_back(r);
        progress.add();
      }
    }
  }
  progress.finish();
  const std::filesystem::path dir(o.out_dir);
  writeOutput("--out-dir", [&] { writeFileAtomic(dir / "runs.csv", runsCsv(report.runs)); });

  std::vector<BoxPlotGroup> plot;
  for (const auto& pb : problems)
    for (const auto& c : configs) {
      report.summary.push_back(summarize(report.runs, pb.name, c));
      plot.push_back({pb.name, c.planner + " " + c.sampler, report.summary.back().times_s});
    }
  writeOutput("--out-dir", [&] {
    writeFileAtomic(dir / "summary.md", summaryMarkdown(report.summary));
    writeBoxPlotPng(dir / "time_to_solve.png", plot,
                    "time to solve (s, log scale; unsolved runs at the time limit)");
  });
  return report;
}

// NaN (no solved run) as null.
nlohmann::json number(double v) {
  return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v);
}

void printJson(const BenchReport& r) {
  nlohmann::json rows = nlohmann::json::array();
  for (const SummaryRow& s : r.summary)
    rows.push_back({{"problem", s.problem},
                    {"planner", s.config.planner},
                    {"sampler", s.config.sampler},
                    {"runs", s.runs},
                    {"solved", s.solved},
                    {"time_q1_s", s.time_q1_s},
                    {"time_median_s", s.time_median_s},
                    {"time_q3_s", s.time_q3_s},
                    {"state_checks_median", number(s.state_checks_median)},
                    {"fcl_calls_median", number(s.fcl_calls_median)},
                    {"roadmap_vertices_median", number(s.roadmap_vertices_median)},
                    {"path_length_median", number(s.path_length_median)},
                    {"fine_recheck_failures", s.fine_failures}});
  const std::filesystem::path dir(r.out_dir);
  nlohmann::json j{{"out_dir", r.out_dir},
                   {"files",
                    {(dir / "runs.csv").string(), (dir / "summary.md").string(),
                     (dir / "time_to_solve.png").string()}},
                   {"runs", r.runs.size()},
                   {"summary", rows}};
  std::cout << j.dump() << "\n";
}

void printText(const BenchReport& r) {
  std::cout << summaryMarkdown(r.summary) << "\nwrote " << r.out_dir
            << "/runs.csv, summary.md, time_to_solve.png\n";
}

int runBench(const BenchOptions& o) {
  printReport(computeBench(o), o.json);
  return kExitSolved;
}

const Registrar reg(
    "bench", "Head-to-head benchmark: voxprm's PRM and OMPL's PRM across samplers", 50,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<BenchOptions>();
      sub.add_option("problems", o->cfgs, "OMPL.app .cfg files")->required();
      sub.add_option("--runs", o->runs, "Runs per configuration (1..2^31 - 1)")
          ->capture_default_str();
      sub.add_option("--time-limit", o->time_limit,
                     timeLimitHelp("Seconds per run (default: each cfg's own)"));
      addSeedOption(sub, o->seed, "Seed of the first run: run i uses seed + i, modulo 2^64");
      sub.add_option("--threads", o->threads, threadsHelp("Threads for voxprm's planner"))
          ->capture_default_str();
      sub.add_option(
          "--ours", o->ours,
          "voxprm samplers to run (space-separated; voxel settings as voxel:uniform=0.3,band=4)");
      addRotationWeightOption(sub, o->rotation_weight);
      sub.footer(voxelSettingsFooter() + kOmplSeedHelp);
      sub.add_option("--ompl", o->ompl, "OMPL samplers to run with OMPL's PRM (space-separated)");
      sub.add_flag("--no-ompl", o->no_ompl, "Run only voxprm's planner");
      sub.add_option("--out-dir", o->out_dir, "Where to write runs.csv, summary.md, the plot")
          ->capture_default_str();
      sub.add_flag("--json", o->json, "print the summary as one JSON object");
      return [o] { return runBench(*o); };
    });

}  // namespace
}  // namespace voxprm::cli
