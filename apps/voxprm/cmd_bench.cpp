// voxprm bench: the head-to-head benchmark. For each problem, in one process and interleaved
// run by run (so that machine noise hits every configuration alike): OMPL's PRM with OMPL's
// samplers and with voxprm's voxel sampler (--ompl), OMPL's other geometric planners with their
// default settings (--ompl-planners), and voxprm's planners (--planners) with each of voxprm's
// samplers at each thread count (--ours, --threads). Same FCL checker, same motion resolution,
// fixed seeds, each cfg's own time limit (or --time-limit). Each side's time runs from the start of
// its set-up to the first path it returns: voxprm's voxel map, shortcut and fine re-validation are
// in it; OMPL's SpaceInformation and planner set-up are, its path simplification (simplifyMax) is
// timed beside. Every solved path (OMPL's simplified and its raw one) is re-checked at 10x finer
// resolution. Writes CSV (one row per run, appended as each run ends; --resume runs only the rows
// it lacks), a Markdown summary (with, per problem, OMPL's best configuration against voxprm's), an
// HTML report of charts (when built with its bundle) and, per problem, OMPL's benchmark log of the
// same runs. Under `mpirun -n N` (a build with VOXPRM_MPI) the runs are shared among the ranks
// and rank 0 writes every output, as one process does (bench_mpi.cpp).
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

#include "bench_mpi.h"
#include "command.h"
#include "output_paths.h"
#include "planner_options.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/benchmark_log.h"
#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/core/memory.h"
#include "voxprm/core/names.h"
#include "voxprm/core/progress.h"
#include "voxprm/core/stats.h"
#include "voxprm/core/timer.h"
#include "voxprm/planning/path_tools.h"
#include "voxprm/planning/planner.h"
#include "voxprm/problem/problem.h"
#include "voxprm/sampling/sampler_registry.h"
#include "voxprm/scene/bench_report.h"
#ifdef VOXPRM_HAVE_OMPL
#include "voxprm/ompl/ompl_adapter.h"
#endif

namespace voxprm::cli {
namespace {

struct BenchOptions {
  std::vector<std::string> cfgs;
  std::int64_t runs{10};                 // integers as std::int64_t (planner_options.h)
  std::optional<double> time_limit;      // absent: each cfg's own
  std::string seed{"1"};                 // parseSeed
  std::vector<std::int64_t> threads{2};  // a row of voxprm's planner per count
  double rotation_weight{0.0};           // PlannerConfig::neighbor_rotation_weight
  std::int64_t simplify{static_cast<std::int64_t>(PlannerConfig{}.simplify_rounds)};
  std::vector<std::string> ours{"uniform",  "gaussian", "bridge",      "obstacle",
                                "maxclear", "medial",   "medial-band", "voxel"};
  std::vector<std::string> planners{kDefaultPlanner};  // voxprm's: rows voxprm-<planner>
  std::vector<std::string> ompl{"uniform", "gaussian", "obstacle", "bridge", "voxel"};
  bool ompl_given{false};  // --ompl on the command line (else its default runs only without
                           // --ompl-planners)
  std::vector<std::string> ompl_planners;
  bool no_ompl{false};
  bool save_paths{false};
  std::string out_dir{"bench-out"};
  bool resume{false};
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

// What --help says of the outputs, the OMPL logs and --resume.
constexpr const char* kOutputHelp =
    "\nOutputs: runs.csv gets each run's row as the run ends, so a bench that is stopped keeps "
    "every finished run. summary.md: a row per problem and configuration. report.html (when "
    "voxprm was built with node and npm): one self-contained page of charts per problem, made "
    "from the same runs (embedded as JSON): time to solve as box plots on a log axis (unsolved "
    "runs marked at the time limit), the runs solved and the solved paths' lengths, a box or bar "
    "per configuration; any browser shows it offline. For a PNG or SVG: python3 -m voxprm.plot "
    "OUT_DIR/runs.csv --out time_to_solve.png (matplotlib). OUT_DIR/<problem>.log is OMPL's "
    "benchmark log of the problem's runs "
    "(ompl::tools::Benchmark's format: ompl_benchmark_statistics.py <problem>.log -d "
    "bench.db makes Planner Arena's database): a planner per row of summary.md, named as its "
    "rows there, with OMPL's run properties where voxprm measures them (time and solved as in "
    "runs.csv, memory: resident set growth in MiB, status, graph states and motions, solution "
    "length and segments of the planner's own path, and for OMPL's planners the "
    "simplification's) and every numeric column of runs.csv under its own name.\n"
    "--resume: runs.csv's rows must be this bench's (same problems, configurations, --seed and "
    "time limit; a larger --runs adds runs) under this voxprm's header; the runs they hold are "
    "not run again, a last line cut short is dropped, and without a runs.csv the bench starts "
    "afresh. OMPL seeds its generator once per process, so OMPL's runs after a resume are not "
    "those an uninterrupted bench would have made; voxprm's are.\n"
    "MPI: under mpirun -n N (a voxprm built with MPI) the runs are shared among the N ranks, each "
    "running its share in planned order; rank 0 writes every output, runs.csv's rows as they end "
    "(then in one process's order), so --resume works as for one process. voxprm's rows are one "
    "process's, timings aside; OMPL's differ, its generator being seeded once per rank.\n";

/// What --help says of --ompl-planners, the threads, the time and the comparison.
std::string omplPlannersHelp() {
#ifdef VOXPRM_HAVE_OMPL
  std::vector<std::string> optimizing;
  for (const auto& p : omplPlannerNames())
    if (omplPlannerOptimizes(p)) optimizing.push_back(p);
  const std::string optimizing_names = joinNames(optimizing);
#else
  const std::string optimizing_names = "none: built without OMPL";
#endif
  return "\nOMPL's planners (--ompl-planners P...): each with OMPL 1.5's default settings (not "
         "the cfg's [planner] section), rows 'ompl-<name>'. Feasibility planners return their "
         "first path; the optimizing ones (" +
         optimizing_names +
         ") get OMPL's path-length objective "
         "with an infinite cost threshold, so that they too return their first path. prm and "
         "prmstar draw with OMPL's default uniform valid-state sampler (sampler column 'uniform'; "
         "--ompl runs OMPL's PRM with each other sampler), the others their own way ('default'). "
         "'all' runs every one. With --ompl-planners and no --ompl, --ompl's default samplers do "
         "not run.\n"
         "Threads: OMPL's planners are single-threaded (threads column 1; OMPL's PRM polls for a "
         "solution from a second, mostly sleeping, thread), so voxprm's row at --threads 1 is the "
         "like-for-like one; --threads 1 2 adds a row of voxprm's planner per count (the voxel "
         "guide of --ompl voxel is built on the first count).\n"
         "Time: from the start of each side's set-up to the first path it returns. voxprm: its "
         "voxel map, the solve, and its shortcut and fine re-validation (it returns nothing before "
         "them; with --simplify N, its simplification is timed beside in simplify_s, as OMPL's). "
         "OMPL: SpaceInformation, problem definition, planner set-up and solve; the path is "
         "then simplified as OMPL's SimpleSetup does (PathSimplifier::simplifyMax), timed beside "
         "(simplify_s), not in the time. Path length (OMPL's SE(3) metric) and turning (the sum of "
         "the angles between consecutive segments of the position polyline, in radians; lower is "
         "smoother) are of the path each side returns, for OMPL the simplified one (raw_* columns: "
         "the planner's own path). Every solved path is re-checked by FCL at 10x OMPL's motion "
         "resolution (fine_recheck_ok; raw_fine_recheck_ok for OMPL's raw path).\n"
         "summary.md then names, per problem, OMPL's best configuration (lowest median time, "
         "unsolved runs at the limit; OMPL's PRM with voxprm's voxel sampler is not OMPL's own and "
         "is left out) and each voxprm row's median time over it, or 'OMPL unsolved in N of M' "
         "when more than half of its runs did not solve (its median is then the limit), and the "
         "path lengths against OMPL's best's simplified paths that pass the re-check.\n";
}

struct Config {
  std::string planner;  // "voxprm-<planner>", "ompl-prm" or "ompl-<planner>"
  std::string sampler;  // "default": an OMPL planner's own sampling
  unsigned threads{1};  // voxprm's planner's threads; OMPL's planners 1
  [[nodiscard]] bool ompl() const { return planner.starts_with("ompl-"); }
  /// OMPL's own: OMPL's planner with OMPL's sampling (not voxprm's sampler inside OMPL).
  [[nodiscard]] bool omplOwn() const { return ompl() && sampler != "voxel"; }
  [[nodiscard]] std::string omplPlanner() const { return planner.substr(5); }
  /// voxprm's planner's name (makePlanner), of a "voxprm-<planner>" row.
  [[nodiscard]] std::string ourPlanner() const { return planner.substr(7); }
  [[nodiscard]] bool operator==(const Config&) const = default;
  [[nodiscard]] std::string label() const {
    return planner + " " + sampler + (ompl() ? "" : " t" + std::to_string(threads));
  }
};

/// A run's results. runFields (below) lists every field, for the ranks of an MPI sweep.
struct Run {
  std::string problem;
  Config config;
  int run{0};
  std::uint64_t seed{0};
  bool solved{false};
  double time_s{0};
  double limit_s{0};  // the run's time limit
  /// The checker's counts over the run (the sampler's preparation and the solve).
  CheckCounters checks;
  /// voxprm's planner's; an OMPL run fills the kOmplFields.
  PlanStats stats;
  bool fine_ok{true};  // solved path passes the 10x finer re-check (true when unsolved)
  double turning_rad{std::numeric_limits<double>::quiet_NaN()};  // positionTurning of the path
  // OMPL: the simplification, and the planner's own path (`path` is then the simplified one).
  bool simplified{false};
  double simplify_s{0};
  std::uint64_t simplify_checks{0};
  double raw_length{0};
  std::size_t raw_states{0};
  bool raw_fine_ok{true};
  std::vector<Pose> path, raw_path;      // kept for --save-paths
  std::string path_file, raw_path_file;  // relative to --out-dir, when saved
  /// voxprm's PlanStatus ("solved", "timeout", "invalid start", "invalid goal"), or OMPL's
  /// PlannerStatus in those words and OMPL's others (OmplRun::status).
  std::string status{"unknown"};
  std::uint64_t rss_bytes{0};  // resident set size right after the solve
  double memory_mb{0};         // rss_bytes less the problem's first, in MiB (0 when below)
  std::string started_at;      // localTimeString of the run's start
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

Run runOurs(const Problem& pb, const MeshChecker& checker, const std::string& planner_name,
            const std::string& sampler, double limit, std::uint64_t seed, unsigned threads,
            double rotation_weight, unsigned simplify) {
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
  pc.simplify_rounds = simplify;
  auto planner = makePlanner(
      planner_name,
      PlanningContext{&bound.checker(), pb.start, pb.goal, bound.allocator(), preprocess_s}, pc);
  const PlanResult res = planner->solve(Deadline(limit - preprocess_s));
  r.time_s = watch.seconds();
  r.rss_bytes = currentRssBytes();  // the roadmap still held
  r.solved = res.solved();
  if (simplify > 0) {
    // To the first path, the shortcut one: the simplification is timed beside, as OMPL's.
    r.simplified = true;
    r.simplify_s = res.stats.simplify_s;
    r.time_s -= r.simplify_s;
  }
  r.status = std::string(toString(res.status));
  r.checks = bound.checker().counters() - checks0;
  r.stats = res.stats;
  // The re-check is FCL's alone, as for OMPL's paths.
  if (r.solved) {
    r.fine_ok = fineCheck(checker, res.path);
    r.turning_rad = positionTurning(res.path);
    r.path = res.path;
  }
  return r;
}

#ifdef VOXPRM_HAVE_OMPL
Run runOmpl(const Problem& pb, const MeshChecker& checker, const Config& c, double limit,
            std::uint64_t seed) {
  Run r;
  std::shared_ptr<const VoxelGuide> guide;
  Stopwatch watch;
  if (c.sampler == "voxel") {
    VoxelSamplerConfig vc = VoxelSamplerConfig::forMode(VoxelSamplerMode::kVoxel);
    vc.threads = c.threads;
    vc.free_seeds_world = {pb.start.p, pb.goal.p};
    guide = VoxelGuide::build(pb.world, pb.robot, checker.space().bounds(), vc);
  }
  r.stats.preprocess_s = watch.seconds();
  const OmplRun o = runOmplPlanner(checker, pb.start, pb.goal, c.omplPlanner(),
                                   c.sampler == "default" ? "" : c.sampler,
                                   limit - r.stats.preprocess_s, seed, guide, /*simplify=*/true);
  // To the first path: the simplification is timed beside.
  r.time_s = r.stats.preprocess_s + o.solve_s;
  r.solved = o.solved;
  r.status = o.status;
  r.rss_bytes = o.rss_bytes;
  r.checks = o.checks;
  r.stats.roadmap_vertices = o.roadmap_vertices;
  r.stats.roadmap_edges = o.roadmap_edges;
  if (!r.solved) return r;
  r.raw_path = o.path;
  r.raw_length = o.path_length;
  r.raw_states = o.path.size();
  r.raw_fine_ok = fineCheck(checker, o.path);
  r.simplified = o.simplified;
  r.simplify_s = o.simplify_s;
  r.simplify_checks = o.simplify_checks.state_checks;
  r.path = o.simplified_path;
  r.stats.path_length = o.simplified_length;
  r.stats.path_states = r.path.size();
  r.fine_ok = fineCheck(checker, r.path);
  r.turning_rad = positionTurning(r.path);
  return r;
}
#endif

std::string fmt(double v, int prec = 3) {
  if (std::isnan(v)) return "-";
  std::ostringstream s;
  s << std::setprecision(prec) << v;
  return s.str();
}

/// A number as runs.csv writes it (6 significant digits; integers whole).
template <class T>
std::string csvNumber(T v) {
  if constexpr (std::is_integral_v<T>) {
    return std::to_string(v);
  } else {
    std::ostringstream s;
    s << std::setprecision(6) << v;
    return s.str();
  }
}

/// One runs.csv field of a run: its column, the column's type in OMPL's benchmark log (REAL,
/// INTEGER, BOOLEAN; null: text, or a column the log leaves out), and the value ("" for none).
struct Cell {
  std::string name;
  const char* type;
  std::string value;
};

/// runs.csv's row of a run, column by column; the counters' columns come from the tables
/// (CheckCounters', PlanStats'), then bench's own (threads, the path's turning, OMPL's
/// simplification and raw path, the status, time limit, memory and start, the saved paths'
/// files), then collision_checks, state_checks' old name, for one release. An OMPL row's
/// path_length, path_states and fine_recheck_ok are of its simplified path.
std::vector<Cell> cellsOf(const Run& r) {
  std::vector<Cell> c;
  const bool ours = !r.config.ompl();
  auto add = [&](std::string name, const char* type, std::string value) {
    c.push_back({std::move(name), type, std::move(value)});
  };
  auto flag = [](bool b) { return std::string(b ? "1" : "0"); };
  add("problem", nullptr, r.problem);
  add("planner", nullptr, r.config.planner);
  add("sampler", nullptr, r.config.sampler);
  add("run", "INTEGER", csvNumber(r.run));
  add("seed", "INTEGER", csvNumber(r.seed));
  add("solved", "BOOLEAN", flag(r.solved));
  add("time_s", "REAL", csvNumber(r.time_s));
  CheckCounters::forEachField(
      [&](const char* name, auto m) { add(name, "INTEGER", csvNumber(r.checks.*m)); });
  PlanStats::forEachField(r.stats, [&](std::string_view name, const auto& v) {
    const bool kept =
        ours || std::find(kOmplFields.begin(), kOmplFields.end(), name) != kOmplFields.end();
    const char* type = std::is_floating_point_v<std::decay_t<decltype(v)>> ? "REAL" : "INTEGER";
    add(std::string(name), type, kept ? csvNumber(v) : "");
  });
  add("fine_recheck_ok", "BOOLEAN", r.solved ? flag(r.fine_ok) : "");
  add("threads", "INTEGER", csvNumber(r.config.threads));
  add("path_turning_rad", "REAL", r.solved ? csvNumber(r.turning_rad) : "");
  add("simplify_s", "REAL", r.simplified ? csvNumber(r.simplify_s) : "");
  add("simplify_state_checks", "INTEGER",
      r.simplified && r.config.ompl() ? csvNumber(r.simplify_checks) : "");
  const bool raw = r.config.ompl() && r.solved;
  add("raw_path_length", "REAL", raw ? csvNumber(r.raw_length) : "");
  add("raw_path_states", "INTEGER", raw ? csvNumber(r.raw_states) : "");
  add("raw_fine_recheck_ok", "BOOLEAN", raw ? flag(r.raw_fine_ok) : "");
  add("status", nullptr, r.status);
  add("time_limit_s", "REAL", csvNumber(r.limit_s));
  add("memory_mb", "REAL", csvNumber(r.memory_mb));
  add("started_at", nullptr, r.started_at);
  add("path_file", nullptr, r.path_file);
  add("raw_path_file", nullptr, r.raw_path_file);
  add("collision_checks", nullptr, csvNumber(r.checks.state_checks));
  return c;
}

/// runs.csv's header line.
std::string csvHeader() {
  std::string line;
  for (const Cell& c : cellsOf(Run{})) line += (line.empty() ? "" : ",") + c.name;
  return line + '\n';
}

/// runs.csv's line of a run.
std::string csvLine(const Run& r) {
  std::string line;
  for (const Cell& c : cellsOf(r)) {
    if (!line.empty()) line.push_back(',');
    line += csvField(c.value);
  }
  return line + '\n';
}

/// A CSV record and the line it starts on (1 = the file's first).
struct CsvRecord {
  std::size_t line{0};
  std::vector<std::string> fields;
};

/// The RFC 4180 records of `text` that a line break ends; a last record without one (a run
/// that was being written when its bench was killed) is left out. `whole_bytes`: where the
/// records read end.
std::vector<CsvRecord> readCsvRecords(const std::string& text, std::size_t& whole_bytes) {
  std::vector<CsvRecord> records;
  CsvRecord cur{.line = 1, .fields = {std::string()}};
  std::size_t line = 1;
  bool quoted = false;
  whole_bytes = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cur.fields.back().push_back('"');
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur.fields.back().push_back(c);
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cur.fields.emplace_back();
    } else if (c == '\n') {
      if (!cur.fields.back().empty() && cur.fields.back().back() == '\r')
        cur.fields.back().pop_back();
      records.push_back(std::move(cur));
      cur = CsvRecord{.line = line, .fields = {std::string()}};
      whole_bytes = i + 1;
    } else {
      cur.fields.back().push_back(c);
    }
  }
  return records;
}

/// A runs.csv row read back, for --resume: its fields by column, and where it is for messages.
class CsvRow {
 public:
  CsvRow(const std::vector<std::string>& header, const CsvRecord& record, std::string where)
      : where_(std::move(where)) {
    if (record.fields.size() != header.size())
      throw InputError(where_ + " has " + std::to_string(record.fields.size()) +
                       " fields, the header " + std::to_string(header.size()));
    for (std::size_t i = 0; i < header.size(); ++i) fields_[header[i]] = record.fields[i];
  }
  [[nodiscard]] const std::string& where() const { return where_; }
  [[nodiscard]] const std::string& text(const std::string& name) const { return fields_.at(name); }
  [[nodiscard]] bool has(const std::string& name) const { return !text(name).empty(); }
  [[nodiscard]] double real(const std::string& name) const {
    const std::string& v = text(name);
    char* end = nullptr;
    const double d = v.empty() ? 0.0 : std::strtod(v.c_str(), &end);
    if (v.empty() || end != v.c_str() + v.size()) bad(name, "a number");
    return d;
  }
  template <class T>
  [[nodiscard]] T integer(const std::string& name) const {
    const std::string& v = text(name);
    T out{};
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
    if (v.empty() || ec != std::errc() || end != v.data() + v.size()) bad(name, "a whole number");
    return out;
  }
  [[nodiscard]] bool flag(const std::string& name) const {
    const std::string& v = text(name);
    if (v != "0" && v != "1") bad(name, "0 or 1");
    return v == "1";
  }

 private:
  [[noreturn]] void bad(const std::string& name, const char* what) const {
    throw InputError(where_ + ": " + name + " '" + text(name) + "' is not " + what);
  }
  std::string where_;
  std::map<std::string, std::string> fields_;
};

/// The run of a runs.csv row (cellsOf's inverse, as far as the summary and the logs need it).
Run runOf(const CsvRow& row) {
  Run r;
  r.problem = row.text("problem");
  r.config.planner = row.text("planner");
  r.config.sampler = row.text("sampler");
  r.config.threads = row.integer<unsigned>("threads");
  r.run = row.integer<int>("run");
  r.seed = row.integer<std::uint64_t>("seed");
  r.solved = row.flag("solved");
  r.time_s = row.real("time_s");
  CheckCounters::forEachField(
      [&](const char* name, auto m) { r.checks.*m = row.integer<std::uint64_t>(name); });
  PlanStats::forEachField(r.stats, [&](const char* name, auto& v) {
    if (!row.has(name)) return;
    if constexpr (std::is_floating_point_v<std::decay_t<decltype(v)>>)
      v = row.real(name);
    else
      v = row.integer<std::decay_t<decltype(v)>>(name);
  });
  if (r.solved) {
    r.fine_ok = row.flag("fine_recheck_ok");
    r.turning_rad = row.real("path_turning_rad");
  }
  r.simplified = row.has("simplify_s");
  if (r.simplified) {
    r.simplify_s = row.real("simplify_s");
    r.simplify_checks = row.integer<std::uint64_t>("simplify_state_checks");
  }
  if (row.has("raw_path_length")) {
    r.raw_length = row.real("raw_path_length");
    r.raw_states = row.integer<std::size_t>("raw_path_states");
    r.raw_fine_ok = row.flag("raw_fine_recheck_ok");
  }
  r.status = row.text("status");
  r.limit_s = row.real("time_limit_s");
  r.memory_mb = row.real("memory_mb");
  r.started_at = row.text("started_at");
  r.path_file = row.text("path_file");
  r.raw_path_file = row.text("raw_path_file");
  return r;
}

/// One configuration's runs on one problem. Unsolved runs count at the time limit in the time
/// quantiles (so a median below the limit means at least half the runs solved).
struct SummaryRow {
  std::string problem{};
  Config config{};
  int runs{0}, solved{0}, fine_failures{0};
  int raw_fine_failures{0};       // OMPL: the planner's own paths failing the re-check
  std::vector<double> times_s{};  // every run's
  double time_q1_s{0}, time_median_s{0}, time_q3_s{0};
  double time_mean_s{0};
  // The median and mean with every unsolved run at exactly the limit (an unsolved run's own time
  // overshoots it by noise): what OMPL's best configuration is chosen by.
  double ranked_median_s{0}, ranked_mean_s{0};
  double state_checks_median{0}, fcl_calls_median{0}, roadmap_vertices_median{0};
  double path_length_median{0};  // over the solved runs (NaN when none solved)
  double turning_median{0};      // over the solved runs
  // Over the solved runs whose path passed the 10x re-check (NaN when none did).
  double valid_path_length_median{0}, valid_turning_median{0};
  double simplify_s_median{0};       // OMPL: over the solved runs (NaN otherwise)
  double raw_path_length_median{0};  // OMPL: over the solved runs (NaN otherwise)
  /// More than half the runs unsolved: the median is the limit, not a time to solve.
  [[nodiscard]] bool censored() const { return 2 * (runs - solved) > runs; }
};

/// Per problem: OMPL's best configuration against each of voxprm's rows (indices into the
/// summary's rows).
struct Comparison {
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::string problem{};
  std::size_t ompl_best{kNone};      // lowest median time among OMPL's own
  std::size_t ompl_shortest{kNone};  // lowest median valid path length among them
  std::vector<std::size_t> ours{};
};

/// What bench did: the runs, their summary and the files written.
struct BenchReport {
  std::vector<Run> runs{};
  std::vector<SummaryRow> summary{};
  std::vector<Comparison> comparisons{};
  std::string out_dir{};
  bool saved_paths{false};
  std::size_t resumed{0};           // rows --resume kept from runs.csv (not run again)
  std::vector<std::string> logs{};  // OMPL benchmark logs, under out_dir
  bool wrote_report{false};         // report.html (false: built without its bundle)
};

SummaryRow summarize(const std::vector<Run>& runs, const std::string& problem, const Config& c) {
  SummaryRow row{.problem = problem, .config = c};
  std::vector<double> checks, fcl, verts, len, turn, valid_len, valid_turn, simplify, raw_len;
  std::vector<double> ranked;
  double time_sum = 0, ranked_sum = 0;
  for (const auto& r : runs) {
    if (r.problem != problem || r.config != c) continue;
    ++row.runs;
    row.times_s.push_back(r.time_s);
    time_sum += r.time_s;
    ranked.push_back(r.solved || !std::isfinite(r.limit_s) ? r.time_s : r.limit_s);
    ranked_sum += ranked.back();
    checks.push_back(static_cast<double>(r.checks.state_checks));
    fcl.push_back(static_cast<double>(r.checks.fcl_calls));
    verts.push_back(static_cast<double>(r.stats.roadmap_vertices));
    if (r.solved) {
      ++row.solved;
      len.push_back(r.stats.path_length);
      turn.push_back(r.turning_rad);
      if (r.fine_ok) {
        valid_len.push_back(r.stats.path_length);
        valid_turn.push_back(r.turning_rad);
      } else {
        ++row.fine_failures;
      }
      if (r.simplified) simplify.push_back(r.simplify_s);
      if (c.ompl()) {
        raw_len.push_back(r.raw_length);
        if (!r.raw_fine_ok) ++row.raw_fine_failures;
      }
    }
  }
  row.time_q1_s = quantile(row.times_s, 0.25);
  row.time_median_s = quantile(row.times_s, 0.5);
  row.time_q3_s = quantile(row.times_s, 0.75);
  row.time_mean_s = row.runs > 0 ? time_sum / row.runs : 0;
  row.ranked_median_s = quantile(ranked, 0.5);
  row.ranked_mean_s = row.runs > 0 ? ranked_sum / row.runs : 0;
  row.state_checks_median = quantile(checks, 0.5);
  row.fcl_calls_median = quantile(fcl, 0.5);
  row.roadmap_vertices_median = quantile(verts, 0.5);
  row.path_length_median = quantile(len, 0.5);
  row.turning_median = quantile(turn, 0.5);
  row.valid_path_length_median = quantile(valid_len, 0.5);
  row.valid_turning_median = quantile(valid_turn, 0.5);
  row.simplify_s_median = quantile(simplify, 0.5);
  row.raw_path_length_median = quantile(raw_len, 0.5);
  return row;
}

/// Per problem, OMPL's best configuration in this run: the lowest median time (unsolved runs
/// at exactly the limit), then the most solved, then the lowest mean time; and its shortest (the
/// lowest median length of simplified paths that passed the re-check). Only OMPL's own
/// configurations; none when the run had no OMPL's own or no voxprm row.
std::vector<Comparison> compare(const std::vector<SummaryRow>& rows) {
  std::vector<Comparison> out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const SummaryRow& r = rows[i];
    auto it = std::find_if(out.begin(), out.end(),
                           [&](const Comparison& c) { return c.problem == r.problem; });
    if (it == out.end()) it = out.insert(out.end(), Comparison{.problem = r.problem});
    if (!r.config.ompl()) {
      it->ours.push_back(i);
      continue;
    }
    if (!r.config.omplOwn()) continue;
    if (it->ompl_best == Comparison::kNone) {
      it->ompl_best = i;
    } else {
      const SummaryRow& b = rows[it->ompl_best];
      if (std::tuple(r.ranked_median_s, -r.solved, r.ranked_mean_s) <
          std::tuple(b.ranked_median_s, -b.solved, b.ranked_mean_s))
        it->ompl_best = i;
    }
    if (!std::isnan(r.valid_path_length_median) &&
        (it->ompl_shortest == Comparison::kNone ||
         r.valid_path_length_median < rows[it->ompl_shortest].valid_path_length_median))
      it->ompl_shortest = i;
  }
  std::erase_if(
      out, [](const Comparison& c) { return c.ompl_best == Comparison::kNone || c.ours.empty(); });
  return out;
}

/// The time cell of voxprm's row against OMPL's best: the ratio of the medians, or why there
/// is none.
std::string timeVerdict(const SummaryRow& ours, const SummaryRow& best) {
  auto unsolved = [](const char* who, const SummaryRow& r) {
    return std::string(who) + " unsolved in " + std::to_string(r.runs - r.solved) + " of " +
           std::to_string(r.runs);
  };
  if (best.censored()) return unsolved("OMPL", best);
  if (ours.censored()) return unsolved("voxprm", ours);
  return fmt(ours.time_median_s / best.time_median_s);
}

std::string ratioText(double ours, double theirs) {
  if (std::isnan(ours) || std::isnan(theirs)) return "-";
  return fmt(ours, 4) + " / " + fmt(theirs, 4) + " (" + fmt(ours / theirs) + ")";
}

/// summary.md: a row per (problem, planner, sampler, threads), then, when OMPL's own and
/// voxprm's planners both ran, each problem's best OMPL configuration against voxprm's rows.
std::string summaryMarkdown(const std::vector<SummaryRow>& rows,
                            const std::vector<Comparison>& comparisons) {
  std::ostringstream md;
  md << "| problem | planner | sampler | threads | solved | time median [q1, q3] (s) | "
        "simplify median (s) | collision checks | FCL calls | roadmap vertices | path length | "
        "turning (rad) | fine re-check failures |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const SummaryRow& r : rows) {
    md << "| " << r.problem << " | " << r.config.planner << " | " << r.config.sampler << " | "
       << r.config.threads << " | " << r.solved << "/" << r.runs << " | " << fmt(r.time_median_s)
       << " [" << fmt(r.time_q1_s) << ", " << fmt(r.time_q3_s) << "] | " << fmt(r.simplify_s_median)
       << " | " << fmt(r.state_checks_median, 6) << " | " << fmt(r.fcl_calls_median, 6) << " | "
       << fmt(r.roadmap_vertices_median, 6) << " | " << fmt(r.path_length_median, 4) << " | "
       << fmt(r.turning_median) << " | " << r.fine_failures;
    if (r.config.ompl()) md << " (raw: " << r.raw_fine_failures << ")";
    md << " |\n";
  }
  if (comparisons.empty()) return md.str();
  md << "\nAgainst OMPL's best configuration: per problem, the OMPL configuration with the lowest "
        "median time (unsolved runs at the limit; OMPL's PRM with voxprm's voxel sampler left "
        "out); time: voxprm's median / OMPL's best's (below 1: voxprm faster), or how many runs "
        "did not solve when more than half did not; path length and turning: medians over the "
        "solved runs whose path passed the 10x re-check, voxprm's / OMPL's best's simplified "
        "(ratio).\n\n"
        "| problem | OMPL best | OMPL solved | OMPL median (s) | voxprm | voxprm solved | "
        "voxprm median (s) | time voxprm / OMPL | path length voxprm / OMPL | turning (rad) "
        "voxprm / OMPL | OMPL's shortest (median length) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Comparison& c : comparisons) {
    const SummaryRow& b = rows[c.ompl_best];
    const std::string shortest = c.ompl_shortest == Comparison::kNone
                                     ? "-"
                                     : rows[c.ompl_shortest].config.label() + " (" +
                                           fmt(rows[c.ompl_shortest].valid_path_length_median, 4) +
                                           ")";
    for (const std::size_t i : c.ours) {
      const SummaryRow& o = rows[i];
      md << "| " << c.problem << " | " << b.config.label() << " | " << b.solved << "/" << b.runs
         << " | " << fmt(b.time_median_s) << " | " << o.config.label() << " | " << o.solved << "/"
         << o.runs << " | " << fmt(o.time_median_s) << " | " << timeVerdict(o, b) << " | "
         << ratioText(o.valid_path_length_median, b.valid_path_length_median) << " | "
         << ratioText(o.valid_turning_median, b.valid_turning_median) << " | " << shortest
         << " |\n";
    }
  }
  return md.str();
}

std::vector<Config> configsOf(const BenchOptions& o) {
  requireInRange("--runs", o.runs, {1, INT32_MAX});
  (void)parseSeed("--seed", o.seed);
  for (const std::int64_t t : o.threads) requireThreadCount("--threads", t);
  requireRotationWeight(o.rotation_weight);
  requireInRange("--simplify", o.simplify, kSimplifyRange);
  if (o.time_limit) requireTimeLimit("--time-limit", *o.time_limit);
  requireOutputFolder("--out-dir", o.out_dir);
  for (const auto& s : o.ours)
    requireKnown("sampler", s.substr(0, s.find(':')), samplerNames(), "--ours: ");
  for (const auto& p : o.planners) requireKnown("planner", p, plannerNames(), "--planners: ");
  std::vector<Config> configs;
  auto add = [&](Config c) {
    if (std::find(configs.begin(), configs.end(), c) == configs.end()) configs.push_back(c);
  };
  const auto first_threads = static_cast<unsigned>(o.threads.front());
#ifdef VOXPRM_HAVE_OMPL
  std::vector<std::string> planner_names = omplPlannerNames();
  planner_names.emplace_back("all");
  for (const auto& p : o.ompl_planners)
    requireKnown("OMPL planner", p, planner_names, "--ompl-planners: ");
  if (!o.no_ompl) {
    if (o.ompl_given || o.ompl_planners.empty())
      for (const auto& s : o.ompl) {
        requireKnown("OMPL sampler", s, omplSamplerNames(), "--ompl: ");
        add({"ompl-prm", s, s == "voxel" ? first_threads : 1u});
      }
    const bool all =
        std::find(o.ompl_planners.begin(), o.ompl_planners.end(), "all") != o.ompl_planners.end();
    for (const auto& p : all ? omplPlannerNames() : o.ompl_planners)
      add({"ompl-" + p, p == "prm" || p == "prmstar" ? "uniform" : "default", 1});
  }
#else
  if (!o.no_ompl)
    throw InputError(
        "voxprm was built without OMPL: install libompl-dev and rebuild, or pass --no-ompl");
#endif
  for (const auto& p : o.planners)
    for (const auto& s : o.ours)
      for (const std::int64_t t : o.threads) add({"voxprm-" + p, s, static_cast<unsigned>(t)});
  return configs;
}

/// A file name's part: `s` with every byte outside [A-Za-z0-9.-] as %XX, so that distinct
/// names stay distinct and '_' can separate the parts.
std::string fileNamePart(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') {
      out.push_back(c);
    } else {
      constexpr const char* kHex = "0123456789ABCDEF";
      out.push_back('%');
      out.push_back(kHex[static_cast<unsigned char>(c) >> 4]);
      out.push_back(kHex[static_cast<unsigned char>(c) & 15]);
    }
  }
  return out;
}

/// A run's identity in runs.csv: what --resume skips when a row has it.
using RunKey = std::tuple<std::string, std::string, std::string, unsigned, int, std::uint64_t>;

RunKey keyOf(const Run& r) {
  return {r.problem, r.config.planner, r.config.sampler, r.config.threads, r.run, r.seed};
}

std::string describe(const RunKey& k) {
  return "run " + std::to_string(std::get<4>(k)) + " (seed " + std::to_string(std::get<5>(k)) +
         ") of " + std::get<1>(k) + " " + std::get<2>(k) + " t" + std::to_string(std::get<3>(k)) +
         " on " + std::get<0>(k);
}

double limitOf(const BenchOptions& o, const Problem& pb) {
  return o.time_limit ? *o.time_limit : (pb.time_limit_s > 0 ? pb.time_limit_s : 60);
}

/// --resume: the runs of the rows of an existing runs.csv, every one a run of this bench at its
/// time limit, none twice; `whole_bytes` is where its last whole line ends (0 and no runs when
/// there is no such file, or no whole line in it). @throws InputError, naming the file and line,
/// for a header other than this voxprm's, a row it cannot read, a row that is not one of
/// `planned` (with its time limit) or a row that appears twice.
std::vector<Run> resumedRuns(const std::filesystem::path& csv,
                             const std::map<RunKey, double>& planned, std::uintmax_t& whole_bytes) {
  whole_bytes = 0;
  std::error_code ec;
  if (!std::filesystem::exists(csv, ec)) return {};
  const std::string where = "--resume: '" + csv.string() + "'";
  std::size_t whole = 0;
  const std::vector<CsvRecord> records = readCsvRecords(readFile(csv, "runs"), whole);
  if (records.empty()) return {};
  std::vector<std::string> header;
  for (const Cell& c : cellsOf(Run{})) header.push_back(c.name);
  const std::vector<std::string>& theirs = records.front().fields;
  if (theirs != header) {
    std::size_t i = 0;
    while (i < theirs.size() && i < header.size() && theirs[i] == header[i]) ++i;
    const std::string found = i < theirs.size() ? "'" + theirs[i] + "'" : "nothing";
    const std::string wanted = i < header.size() ? "'" + header[i] + "'" : "nothing";
    throw InputError(where + " line 1: column " + std::to_string(i + 1) + " is " + found +
                     ", this voxprm writes " + wanted +
                     " there; bench into another --out-dir, or drop --resume to start afresh");
  }
  std::vector<Run> runs;
  std::set<RunKey> seen;
  for (std::size_t i = 1; i < records.size(); ++i) {
    const CsvRow row(header, records[i], where + " line " + std::to_string(records[i].line));
    Run r = runOf(row);
    const RunKey key = keyOf(r);
    const auto it = planned.find(key);
    if (it == planned.end())
      throw InputError(row.where() + ": " + describe(key) +
                       " is not a run of this bench; resume with the options that wrote it");
    if (csvNumber(it->second) != row.text("time_limit_s"))
      throw InputError(row.where() + ": " + describe(key) + " ran with a time limit of " +
                       row.text("time_limit_s") + " s, this bench's is " + csvNumber(it->second) +
                       " s; resume with the --time-limit that wrote it");
    if (!seen.insert(key).second)
      throw InputError(row.where() + ": " + describe(key) + " appears twice");
    runs.push_back(std::move(r));
  }
  whole_bytes = whole;
  return runs;
}

/// The run's paths under OUT_DIR/paths/<problem>/, named in the run's row.
void savePaths(const std::filesystem::path& dir, Run& r) {
  if (!r.solved) return;
  const std::filesystem::path sub = std::filesystem::path("paths") / fileNamePart(r.problem);
  (void)createFolder(dir / sub);
  const std::string stem = r.config.planner + "_" + fileNamePart(r.config.sampler) + "_t" +
                           std::to_string(r.config.threads) + "_" + std::to_string(r.run);
  r.path_file = (sub / (stem + ".path")).string();
  writePath(dir / r.path_file, r.path);
  if (r.config.ompl()) {
    r.raw_path_file = (sub / (stem + ".raw.path")).string();
    writePath(dir / r.raw_path_file, r.raw_path);
  }
}

std::string vecText(const Vec3& v) {
  std::ostringstream s;
  s << std::setprecision(9) << v.x() << ' ' << v.y() << ' ' << v.z();
  return s.str();
}

std::string poseText(const Pose& x) {
  std::ostringstream s;
  s << std::setprecision(9) << vecText(x.p) << ", quaternion " << x.q.x() << ' ' << x.q.y() << ' '
    << x.q.z() << ' ' << x.q.w();
  return s.str();
}

/// The problem's OMPL benchmark log: one experiment, a planner per configuration with its runs
/// (in run order), OMPL's run properties where voxprm measures them, and every runs.csv column
/// but the text ones under its own name.
BenchmarkLog benchmarkLog(const BenchOptions& o, const Problem& pb, const MeshChecker& checker,
                          const std::vector<Config>& configs, const std::vector<Run>& runs) {
  BenchmarkLog log;
  log.version = VOXPRM_VERSION;
  log.experiment = pb.name;
  log.host = hostName();
  log.cpu_info = cpuInfo();
  log.seed = std::to_string(parseSeed("--seed", o.seed));
  log.time_limit_s = limitOf(o, pb);
  const auto as_limit = addressSpaceLimit();
  log.memory_limit_mb = as_limit ? static_cast<double>(as_limit->limit_bytes) / (1 << 20)
                                 : std::numeric_limits<double>::infinity();
  log.run_count = static_cast<std::uint64_t>(o.runs);
  std::ostringstream setup;
  setup << "voxprm bench, problem " << pb.name << "\ncfg: " << pb.cfg_path.string()
        << "\nrobot: " << pb.robot_path.string() << "\nworld: " << pb.world_path.string()
        << "\nbounds: " << vecText(pb.bounds.min) << " to " << vecText(pb.bounds.max)
        << "\nstart: " << poseText(pb.start) << "\ngoal: " << poseText(pb.goal)
        << "\nmotion resolution (longest valid segment fraction): "
        << checker.space().segmentFraction()
        << "\ntime: from the start of each side's set-up to the first path it returns "
           "(voxprm's voxel map, shortcut and fine re-validation in it; OMPL's path "
           "simplification beside it, as simplification time)"
        << "\nre-check: every solved path at 10x finer motion resolution (fine_recheck_ok)\n";
  log.setup = setup.str();
  for (const Run& r : runs) {
    if (r.problem != pb.name) continue;
    log.total_time_s += r.time_s + r.simplify_s;
    if (log.start_time.empty() || (!r.started_at.empty() && r.started_at < log.start_time))
      log.start_time = r.started_at;
  }
  // OMPL's status enum, by the words runs.csv holds (OmplRun::status, voxprm's PlanStatus).
  static const std::map<std::string, int> kStatus = {{"invalid start", 1},
                                                     {"invalid goal", 2},
                                                     {"unrecognized goal type", 3},
                                                     {"timeout", 4},
                                                     {"approximate solution", 5},
                                                     {"solved", 6},
                                                     {"crash", 7},
                                                     {"abort", 8}};
  for (const Config& c : configs) {
    BenchmarkLogPlanner p{.name = c.label()};
#ifdef VOXPRM_HAVE_OMPL
    if (c.ompl())
      p.common = omplPlannerSettings(checker, pb.start, pb.goal, c.omplPlanner(),
                                     parseSeed("--seed", o.seed));
#endif
    if (!c.ompl()) {
      const PlannerConfig pc;
      p.common["name"] = "voxprm " + c.ourPlanner();
      p.common["batch_size"] = std::to_string(pc.batch_size);
      p.common["shortcut_attempts"] = std::to_string(pc.shortcut_attempts);
      p.common["simplify_rounds"] = std::to_string(o.simplify);
      p.common["revalidate_scale"] = csvNumber(pc.revalidate_scale);
      p.common["neighbor_rotation_weight"] = csvNumber(o.rotation_weight);
      p.common["longest_valid_segment_fraction"] = csvNumber(checker.space().segmentFraction());
    }
    p.common["sampler"] = c.sampler;
    p.common["threads"] = std::to_string(c.threads);
    std::vector<const Run*> mine;
    for (const Run& r : runs)
      if (r.problem == pb.name && r.config == c) mine.push_back(&r);
    std::stable_sort(mine.begin(), mine.end(),
                     [](const Run* a, const Run* b) { return a->run < b->run; });
    for (const Run* r : mine) {
      std::map<std::string, std::string> props;
      std::map<std::string, std::string> cell;
      for (const Cell& x : cellsOf(*r)) {
        cell[x.name] = x.value;
        if (x.type != nullptr && x.name != "collision_checks" && !x.value.empty())
          props[x.name + " " + x.type] = x.value;
      }
      props["time REAL"] = cell["time_s"];
      props["memory REAL"] = cell["memory_mb"];
      const auto status = kStatus.find(r->status);
      props["status ENUM"] = std::to_string(status == kStatus.end() ? 0 : status->second);
      props["solved BOOLEAN"] = cell["solved"];
      props["graph states INTEGER"] = cell["roadmap_vertices"];
      props["graph motions INTEGER"] = cell["roadmap_edges"];
      if (r->solved) {
        // The planner's own path: OMPL's raw one, voxprm's as it returns it.
        const bool raw = c.ompl();
        const std::size_t states = raw ? r->raw_states : r->stats.path_states;
        props["approximate solution BOOLEAN"] = "0";
        props["solution length REAL"] = cell[raw ? "raw_path_length" : "path_length"];
        props["solution segments INTEGER"] = csvNumber(states > 0 ? states - 1 : 0);
        if (r->simplified) {
          props["simplification time REAL"] = cell["simplify_s"];
          props["simplified solution length REAL"] = cell["path_length"];
          props["simplified solution segments INTEGER"] =
              csvNumber(r->stats.path_states > 0 ? r->stats.path_states - 1 : 0);
        }
      }
      p.runs.push_back(std::move(props));
    }
    log.planners.push_back(std::move(p));
  }
  return log;
}

/// The five numbers of a box (min, quartiles and median as summary.md's, max) and the values.
nlohmann::json boxJson(const std::vector<double>& v) {
  if (v.empty()) return nullptr;
  return {{"min", *std::min_element(v.begin(), v.end())},
          {"q1", quantile(v, 0.25)},
          {"median", quantile(v, 0.5)},
          {"q3", quantile(v, 0.75)},
          {"max", *std::max_element(v.begin(), v.end())},
          {"values", v}};
}

/// report.html's data (bench_report.h's fields): every run and, per problem and configuration,
/// the boxes of the time to solve (every run's time, as summary.md's median) and of the solved
/// runs' path lengths.
nlohmann::json reportJson(const BenchOptions& o, const std::vector<Problem>& problems,
                          const std::vector<Config>& configs, const BenchReport& report) {
  nlohmann::json j{{"title", "voxprm bench"}, {"version", VOXPRM_VERSION}};
  nlohmann::json pbs = nlohmann::json::array(), cfgs = nlohmann::json::array();
  for (const Problem& pb : problems)
    pbs.push_back({{"name", pb.name}, {"time_limit_s", limitOf(o, pb)}});
  for (const Config& c : configs)
    cfgs.push_back({{"label", c.label()},
                    {"planner", c.planner},
                    {"sampler", c.sampler},
                    {"threads", c.threads},
                    {"family", !c.ompl()     ? "voxprm"
                               : c.omplOwn() ? "ompl"
                                             : "ompl-voxel"}});
  auto index = [&](const Config& c) {
    return static_cast<std::size_t>(std::find(configs.begin(), configs.end(), c) - configs.begin());
  };
  nlohmann::json runs = nlohmann::json::array(), summary = nlohmann::json::array();
  for (const Run& r : report.runs)
    runs.push_back({{"problem", r.problem},
                    {"config", index(r.config)},
                    {"run", r.run},
                    {"solved", r.solved},
                    {"time_s", r.time_s},
                    {"time_limit_s", r.limit_s},
                    {"path_length", r.solved ? nlohmann::json(r.stats.path_length) : nullptr},
                    {"status", r.status}});
  for (const SummaryRow& s : report.summary) {
    std::vector<double> lengths;
    for (const Run& r : report.runs)
      if (r.problem == s.problem && r.config == s.config && r.solved)
        lengths.push_back(r.stats.path_length);
    summary.push_back({{"problem", s.problem},
                       {"config", index(s.config)},
                       {"runs", s.runs},
                       {"solved", s.solved},
                       {"time_s", boxJson(s.times_s)},
                       {"path_length", boxJson(lengths)}});
  }
  j["problems"] = std::move(pbs);
  j["configs"] = std::move(cfgs);
  j["runs"] = std::move(runs);
  j["summary"] = std::move(summary);
  return j;
}

/// What every rank plans alike: the configurations, the problems and their runs.
struct BenchPlan {
  std::vector<Config> configs;
  std::vector<Problem> problems;
  std::uint64_t first_seed{0};
  /// Each planned run with its time limit, and (keys) the runs in planned order: for each
  /// problem, for each run, for each configuration.
  std::map<RunKey, double> planned;
  std::vector<RunKey> keys;
  /// Modulo 2^64: the seeds after 2^64 - 1 are 0, 1, ...
  [[nodiscard]] std::uint64_t seedOf(int run) const {
    return first_seed + static_cast<std::uint64_t>(run);
  }
};

BenchPlan planBench(const BenchOptions& o) {
  BenchPlan plan;
  plan.configs = configsOf(o);
  plan.first_seed = parseSeed("--seed", o.seed);
  for (const auto& c : o.cfgs) plan.problems.push_back(loadProblem(c));
  for (const auto& pb : plan.problems)
    for (int run = 0; run < o.runs; ++run)
      for (const auto& c : plan.configs) {
        const RunKey key{pb.name, c.planner, c.sampler, c.threads, run, plan.seedOf(run)};
        plan.planned[key] = limitOf(o, pb);
        plan.keys.push_back(key);
      }
  return plan;
}

/// Which rank runs planned run `index` (BenchRanks::owner of its (problem, run) pair and
/// configuration).
int ownerOf(const BenchRanks& ranks, const BenchPlan& plan, std::size_t index) {
  return ranks.owner(index / plan.configs.size(), index % plan.configs.size());
}

/// Which planned runs are still to run (1) and which runs.csv has (0), by planned index.
using Pending = std::vector<std::uint8_t>;

/// Rank 0's word to the other ranks after its set-up: "K" then a '0' or '1' per planned run. An
/// empty word says the set-up failed (rank 0 prints why).
std::string pendingWord(const Pending& pending) {
  std::string word = "K";
  for (std::uint8_t t : pending) word.push_back(t != 0 ? '1' : '0');
  return word;
}

/// The word's runs; nullopt for the empty word.
std::optional<Pending> pendingOfWord(const std::string& word) {
  if (word.empty()) return std::nullopt;
  Pending pending;
  for (std::size_t i = 1; i < word.size(); ++i) pending.push_back(word[i] == '1' ? 1 : 0);
  return pending;
}

/// Runs, in planned order, the planned runs that `pending` marks and that are this rank's, handing
/// each to `finished` with its index as it ends.
void runShare(const BenchOptions& o, const BenchPlan& plan, const Pending& pending,
              const BenchRanks& ranks, const std::function<void(std::size_t, Run)>& finished) {
  const std::size_t per_problem = static_cast<std::size_t>(o.runs) * plan.configs.size();
  auto mine = [&](std::size_t index) {
    return pending[index] != 0 && ownerOf(ranks, plan, index) == ranks.rank();
  };
  for (std::size_t p = 0; p < plan.problems.size(); ++p) {
    const std::size_t first = p * per_problem;
    bool any = false;
    for (std::size_t i = first; i < first + per_problem && !any; ++i) any = mine(i);
    if (!any) continue;
    const Problem& pb = plan.problems[p];
    const double limit = limitOf(o, pb);
    const MeshChecker checker(pb.robot, pb.world, Se3Space(pb.bounds));
    const std::uint64_t rss0 = currentRssBytes();
    std::size_t index = first;
    for (int run = 0; run < o.runs; ++run) {
      const std::uint64_t seed = plan.seedOf(run);
      for (const auto& c : plan.configs) {
        if (!mine(index++)) continue;
        const std::string started_at = localTimeString(std::chrono::system_clock::now());
        Run r;
#ifdef VOXPRM_HAVE_OMPL
        if (c.ompl())
          r = runOmpl(pb, checker, c, limit, seed);
        else
#endif
          r = runOurs(pb, checker, c.ourPlanner(), c.sampler, limit, seed, c.threads,
                      o.rotation_weight, static_cast<unsigned>(o.simplify));
        r.problem = pb.name;
        r.limit_s = limit;
        r.config = c;
        r.run = run;
        r.seed = seed;
        r.started_at = started_at;
        r.memory_mb = r.rss_bytes > rss0 ? static_cast<double>(r.rss_bytes - rss0) / (1 << 20) : 0;
        finished(index - 1, std::move(r));
      }
    }
  }
}

/// A run as bytes, for a rank to hand it to rank 0 whole: every field of Run at full precision
/// (runs.csv's 6 digits would move the summary's medians), its paths too, in the host's byte
/// order (the ranks of a job share one architecture).
class RunWriter {
 public:
  template <class T>
  requires std::is_trivially_copyable_v<T>
  void operator()(const T& v) { bytes_.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void operator()(const std::string& s) {
    (*this)(static_cast<std::uint64_t>(s.size()));
    bytes_ += s;
  }
  void operator()(const std::vector<Pose>& path) {
    (*this)(static_cast<std::uint64_t>(path.size()));
    for (const Pose& x : path)
      for (const double v : {x.p.x(), x.p.y(), x.p.z(), x.q.x(), x.q.y(), x.q.z(), x.q.w()})
        (*this)(v);
  }
  [[nodiscard]] std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class RunReader {
 public:
  explicit RunReader(const std::string& bytes) : bytes_(bytes) {}
  template <class T>
  requires std::is_trivially_copyable_v<T>
  void operator()(T& v) {
    need(sizeof v);
    std::memcpy(&v, bytes_.data() + at_, sizeof v);
    at_ += sizeof v;
  }
  void operator()(std::string& s) {
    std::uint64_t n = 0;
    (*this)(n);
    need(n);
    s.assign(bytes_, at_, n);
    at_ += n;
  }
  void operator()(std::vector<Pose>& path) {
    std::uint64_t n = 0;
    (*this)(n);
    need(n * 7 * sizeof(double));
    path.resize(n);
    for (Pose& x : path) {
      std::array<double, 7> v{};
      for (double& d : v) (*this)(d);
      x.p = Vec3(v[0], v[1], v[2]);
      x.q = Quat(v[6], v[3], v[4], v[5]);
    }
  }
  [[nodiscard]] bool done() const { return at_ == bytes_.size(); }

 private:
  void need(std::uint64_t n) const {
    if (n > bytes_.size() - at_) throw std::runtime_error("bench: a rank's run is cut short");
  }
  const std::string& bytes_;
  std::size_t at_{0};
};

/// Every field of a run, in one order for writing and reading.
template <class Io, class R>
void runFields(Io& io, R& r) {
  static_assert(std::is_trivially_copyable_v<CheckCounters>);
  static_assert(std::is_trivially_copyable_v<PlanStats>);
  io(r.problem);
  io(r.config.planner);
  io(r.config.sampler);
  io(r.config.threads);
  io(r.run);
  io(r.seed);
  io(r.solved);
  io(r.time_s);
  io(r.limit_s);
  io(r.checks);
  io(r.stats);
  io(r.fine_ok);
  io(r.turning_rad);
  io(r.simplified);
  io(r.simplify_s);
  io(r.simplify_checks);
  io(r.raw_length);
  io(r.raw_states);
  io(r.raw_fine_ok);
  io(r.path);
  io(r.raw_path);
  io(r.path_file);
  io(r.raw_path_file);
  io(r.status);
  io(r.rss_bytes);
  io(r.memory_mb);
  io(r.started_at);
}

std::string runBytes(std::uint64_t index, const Run& r) {
  RunWriter w;
  w(index);
  runFields(w, r);
  return w.take();
}

std::pair<std::size_t, Run> runOfBytes(const std::string& bytes) {
  RunReader reader(bytes);
  std::uint64_t index = 0;
  Run r;
  reader(index);
  runFields(reader, r);
  if (!reader.done()) throw std::runtime_error("bench: a rank's run has bytes left over");
  return {static_cast<std::size_t>(index), std::move(r)};
}

/// A rank other than 0 under mpirun: waits for rank 0's set-up, runs its share of the sweep
/// and sends each run to rank 0 as it ends. Returns the exit status (2 when rank 0's set-up
/// failed: rank 0 printed why); a failure here goes to rank 0, which prints it and ends the job.
int runBenchRank(const BenchOptions& o, BenchRanks& ranks) {
  const std::optional<Pending> pending = pendingOfWord(ranks.broadcast(""));
  if (!pending) return kExitBadInput;
  try {
    const BenchPlan plan = planBench(o);
    if (pending->size() != plan.keys.size())
      throw std::logic_error("bench: rank 0 planned " + std::to_string(pending->size()) +
                             " runs, this rank " + std::to_string(plan.keys.size()));
    runShare(o, plan, *pending, ranks, [&](std::size_t index, Run r) {
      if (!o.save_paths) {
        r.path.clear();
        r.raw_path.clear();
      }
      ranks.sendToRoot(runBytes(index, r));
    });
  } catch (...) {
    const auto [status, line] =
        errorLine(std::current_exception(), "rank " + std::to_string(ranks.rank()) + ": ");
    ranks.failToRoot(status, line);
  }
  return kExitSolved;
}

/// Runs every configuration on every problem (with --resume, those runs.csv lacks), appending
/// each run's row to runs.csv as it ends, then writes summary.md, the plot and the logs. Under
/// mpirun this is rank 0's part: the other ranks (runBenchRank) run their shares of the runs
/// and rank 0 writes every row (bench_mpi.cpp).
BenchReport computeBench(const BenchOptions& o, BenchRanks& ranks) {
  BenchPlan plan;
  BenchReport report{.out_dir = o.out_dir, .saved_paths = o.save_paths};
  const std::filesystem::path dir(o.out_dir);
  const std::filesystem::path csv_path = dir / "runs.csv";
  std::optional<OutputFolder> folder;
  std::optional<AppendFile> csv;
  Pending pending;
  try {
    plan = planBench(o);
    folder.emplace("--out-dir", o.out_dir);
    std::uintmax_t keep_bytes = 0;
    if (o.resume) report.runs = resumedRuns(csv_path, plan.planned, keep_bytes);
    report.resumed = report.runs.size();
    std::set<RunKey> done;
    for (const Run& r : report.runs) done.insert(keyOf(r));
    for (const RunKey& key : plan.keys) pending.push_back(done.contains(key) ? 0 : 1);

    std::error_code ec;
    const bool fresh = keep_bytes == 0;
    const bool existed = std::filesystem::exists(csv_path, ec);
    writeOutput("--out-dir", [&] {
      csv.emplace(csv_path, keep_bytes);
      if (!fresh) return;
      try {
        csv->append(csvHeader());
      } catch (const OutputError&) {
        csv.reset();
        if (!existed) std::filesystem::remove(csv_path, ec);  // a failed bench leaves no file
        throw;
      }
    });
  } catch (...) {
    (void)ranks.broadcast("");  // the other ranks end with status 2; main prints the line
    throw;
  }
  (void)ranks.broadcast(pendingWord(pending));
  const std::uintmax_t kept_bytes = csv->size();  // the header and the rows --resume kept

  std::size_t total = 0, theirs = 0;
  for (std::size_t i = 0; i < plan.keys.size(); ++i)
    if (pending[i] != 0) {
      ++total;
      if (ownerOf(ranks, plan, i) != 0) ++theirs;
    }
  Progress progress("benchmark runs", total, !quiet() && !o.json);
  std::mutex finished_mutex;                          // rank 0's main thread and its receiver
  std::vector<std::pair<std::size_t, Run>> finished;  // planned index, run; as they ended
  auto take = [&](std::size_t index, Run r) {
    const std::lock_guard lock(finished_mutex);
    writeOutput("--out-dir", [&] {
      if (o.save_paths) savePaths(dir, r);
      csv->append(csvLine(r));
    });
    r.path.clear();  // written (or not wanted): the summary needs none
    r.raw_path.clear();
    finished.emplace_back(index, std::move(r));
    progress.add();
  };
  ranks.startReceiving(theirs, [&](const std::string& bytes) {
    auto [index, r] = runOfBytes(bytes);
    take(index, std::move(r));
  });
  try {
    runShare(o, plan, pending, ranks, take);
    ranks.finishReceiving();
  } catch (...) {
    if (ranks.size() == 1) throw;
    const auto [status, line] = errorLine(std::current_exception());
    ranks.abortAll(status, line);
  }
  progress.finish();
  csv.reset();
  // Rows from several ranks end in any order: runs.csv is rewritten in one process's, the kept
  // rows as they were, then this bench's in planned order.
  const auto by_index = [](const auto& a, const auto& b) { return a.first < b.first; };
  if (!std::is_sorted(finished.begin(), finished.end(), by_index)) {
    std::sort(finished.begin(), finished.end(), by_index);
    writeOutput("--out-dir", [&] {
      std::string text = readFile(csv_path, "runs").substr(0, kept_bytes);
      for (const auto& [index, r] : finished) text += csvLine(r);
      writeFileAtomic(csv_path, text);
    });
  }
  for (auto& [index, r] : finished) report.runs.push_back(std::move(r));

  const std::vector<Config>& configs = plan.configs;
  const std::vector<Problem>& problems = plan.problems;

  for (const auto& pb : problems)
    for (const auto& c : configs) report.summary.push_back(summarize(report.runs, pb.name, c));
  report.comparisons = compare(report.summary);
  std::vector<std::pair<std::string, std::string>> logs;  // file name, text
  for (const auto& pb : problems) {
    const MeshChecker checker(pb.robot, pb.world, Se3Space(pb.bounds));
    logs.emplace_back(fileNamePart(pb.name) + ".log",
                      benchmarkLogText(benchmarkLog(o, pb, checker, configs, report.runs)));
  }
  writeOutput("--out-dir", [&] {
    writeFileAtomic(dir / "summary.md", summaryMarkdown(report.summary, report.comparisons));
    if (benchReportAvailable()) {
      // Bytes that are not UTF-8 (a cfg's name) as U+FFFD rather than an exception.
      writeBenchReport(dir / "report.html",
                       reportJson(o, problems, configs, report)
                           .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
      report.wrote_report = true;
    } else {
      // An earlier bench's report would be taken for this one's.
      std::error_code ec;
      std::filesystem::remove(dir / "report.html", ec);
    }
    for (const auto& [name, text] : logs) {
      writeFileAtomic(dir / name, text);
      report.logs.push_back(name);
    }
  });
  return report;
}

// NaN (no solved run) as null.
nlohmann::json number(double v) {
  return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v);
}

nlohmann::json configJson(const Config& c) {
  return {{"planner", c.planner}, {"sampler", c.sampler}, {"threads", c.threads}};
}

void printJson(const BenchReport& r) {
  nlohmann::json rows = nlohmann::json::array();
  for (const SummaryRow& s : r.summary)
    rows.push_back({{"problem", s.problem},
                    {"planner", s.config.planner},
                    {"sampler", s.config.sampler},
                    {"threads", s.config.threads},
                    {"runs", s.runs},
                    {"solved", s.solved},
                    {"time_q1_s", s.time_q1_s},
                    {"time_median_s", s.time_median_s},
                    {"time_q3_s", s.time_q3_s},
                    {"state_checks_median", number(s.state_checks_median)},
                    {"fcl_calls_median", number(s.fcl_calls_median)},
                    {"roadmap_vertices_median", number(s.roadmap_vertices_median)},
                    {"path_length_median", number(s.path_length_median)},
                    {"path_turning_rad_median", number(s.turning_median)},
                    {"simplify_s_median", number(s.simplify_s_median)},
                    {"raw_path_length_median", number(s.raw_path_length_median)},
                    {"fine_recheck_failures", s.fine_failures},
                    {"raw_fine_recheck_failures",
                     s.config.ompl() ? nlohmann::json(s.raw_fine_failures) : nullptr}});
  nlohmann::json against = nlohmann::json::array();
  for (const Comparison& c : r.comparisons) {
    const SummaryRow& b = r.summary[c.ompl_best];
    nlohmann::json best = configJson(b.config);
    best["runs"] = b.runs;
    best["solved"] = b.solved;
    best["time_median_s"] = b.time_median_s;
    best["censored"] = b.censored();
    best["valid_path_length_median"] = number(b.valid_path_length_median);
    best["valid_path_turning_rad_median"] = number(b.valid_turning_median);
    nlohmann::json shortest = nullptr;
    if (c.ompl_shortest != Comparison::kNone) {
      const SummaryRow& sh = r.summary[c.ompl_shortest];
      shortest = configJson(sh.config);
      shortest["valid_path_length_median"] = sh.valid_path_length_median;
    }
    nlohmann::json ours = nlohmann::json::array();
    for (const std::size_t i : c.ours) {
      const SummaryRow* o = &r.summary[i];
      nlohmann::json j = configJson(o->config);
      j["runs"] = o->runs;
      j["solved"] = o->solved;
      j["time_median_s"] = o->time_median_s;
      j["censored"] = o->censored();
      j["time_ratio"] = b.censored() || o->censored()
                            ? nlohmann::json(nullptr)
                            : nlohmann::json(o->time_median_s / b.time_median_s);
      j["time_verdict"] = timeVerdict(*o, b);
      j["valid_path_length_median"] = number(o->valid_path_length_median);
      j["path_length_ratio"] = number(o->valid_path_length_median / b.valid_path_length_median);
      j["valid_path_turning_rad_median"] = number(o->valid_turning_median);
      ours.push_back(j);
    }
    against.push_back({{"problem", c.problem},
                       {"ompl_best", best},
                       {"ompl_shortest", shortest},
                       {"voxprm", ours}});
  }
  const std::filesystem::path dir(r.out_dir);
  nlohmann::json files = {(dir / "runs.csv").string(), (dir / "summary.md").string()};
  if (r.wrote_report) files.push_back((dir / "report.html").string());
  const nlohmann::json report_html =
      r.wrote_report ? nlohmann::json((dir / "report.html").string()) : nlohmann::json(nullptr);
  for (const std::string& log : r.logs) files.push_back((dir / log).string());
  if (r.saved_paths) files.push_back((dir / "paths").string());
  nlohmann::json j{{"out_dir", r.out_dir},      {"files", files},  {"runs", r.runs.size()},
                   {"runs_resumed", r.resumed}, {"summary", rows}, {"against_ompl_best", against},
                   {"report_html", report_html}};
  std::cout << j.dump() << "\n";
}

void printText(const BenchReport& r) {
  std::cout << summaryMarkdown(r.summary, r.comparisons) << "\n";
  if (r.resumed > 0)
    std::cout << "resumed: " << r.resumed << " of " << r.runs.size() << " runs kept from runs.csv, "
              << r.runs.size() - r.resumed << " run now\n";
  std::cout << "wrote " << r.out_dir << "/runs.csv, summary.md"
            << (r.wrote_report ? ", report.html" : "");
  for (const std::string& log : r.logs) std::cout << ", " << log;
  std::cout << (r.saved_paths ? ", paths/" : "") << "\n";
  // Why report.html was not written, and what draws the times instead.
  if (!r.wrote_report) {
    const std::filesystem::path dir(r.out_dir);
    std::cout << "no report.html: voxprm was built without the bench report (npm not found at "
                 "build time); python3 -m voxprm.plot "
              << (dir / "runs.csv").string() << " --out " << (dir / "time_to_solve.png").string()
              << " draws the times as a PNG\n";
  }
}

int runBench(const BenchOptions& o) {
  BenchRanks ranks;
  if (!ranks.root()) return runBenchRank(o, ranks);
  printReport(computeBench(o, ranks), o.json);
  return kExitSolved;
}

const Registrar reg(
    "bench", "Head-to-head benchmark: voxprm's planners against OMPL's PRM and OMPL's planners", 50,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<BenchOptions>();
      sub.add_option("problems", o->cfgs, "OMPL.app .cfg files")->required();
      sub.add_option("--runs", o->runs, "Runs per configuration (1..2^31 - 1)")
          ->capture_default_str();
      sub.add_option("--time-limit", o->time_limit,
                     timeLimitHelp("Seconds per run (default: each cfg's own)"));
      addSeedOption(sub, o->seed, "Seed of the first run: run i uses seed + i, modulo 2^64");
      sub.add_option("--threads", o->threads,
                     threadsHelp("Threads of voxprm's planner, space-separated: a row of each "
                                 "--ours sampler per count (1 is like-for-like with OMPL's "
                                 "single-threaded planners)"))
          ->capture_default_str();
      sub.add_option(
          "--ours", o->ours,
          "voxprm samplers to run (space-separated; voxel settings as voxel:uniform=0.3,band=4)");
      sub.add_option("--planners", o->planners,
                     "voxprm planners to run, each with every --ours sampler (space-separated; "
                     "rows voxprm-<planner>): " +
                         joinNames(plannerNames()))
          ->capture_default_str();
      addRotationWeightOption(sub, o->rotation_weight);
      addSimplifyOption(sub, o->simplify);
      sub.footer(voxelSettingsFooter() + kOmplSeedHelp + omplPlannersHelp() + kOutputHelp);
      CLI::Option* ompl = sub.add_option(
          "--ompl", o->ompl,
          "OMPL samplers to run with OMPL's PRM (space-separated; default: uniform gaussian "
          "obstacle bridge voxel, none when --ompl-planners is given)");
#ifdef VOXPRM_HAVE_OMPL
      const std::string planners = joinNames(omplPlannerNames());
#else
      const std::string planners = "none: built without OMPL";
#endif
      sub.add_option("--ompl-planners", o->ompl_planners,
                     "OMPL planners to run with their default settings (space-separated, or "
                     "all; default none): " +
                         planners);
      sub.add_flag("--no-ompl", o->no_ompl, "Run only voxprm's planner");
      sub.add_flag("--save-paths", o->save_paths,
                   "Write every solved run's path under OUT_DIR/paths/<problem>/ (OMPL: the "
                   "simplified path, and the planner's own as .raw.path); runs.csv names them");
      sub.add_option("--out-dir", o->out_dir,
                     "Where to write runs.csv (a row appended as each run ends), summary.md, "
                     "report.html (charts) and OMPL's benchmark log of each problem "
                     "(<problem>.log)")
          ->capture_default_str();
      sub.add_flag("--resume", o->resume,
                   "Keep the rows of OUT_DIR/runs.csv (a bench that was stopped) and run only "
                   "the runs it lacks; then write the summary, report and logs of all of them");
      sub.add_flag("--json", o->json, "print the summary as one JSON object");
      return [o, ompl] {
        o->ompl_given = ompl->count() > 0;
        return runBench(*o);
      };
    });

}  // namespace
}  // namespace voxprm::cli
