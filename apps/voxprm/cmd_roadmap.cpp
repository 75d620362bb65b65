// voxprm roadmap build: grows a multi-query roadmap for an OMPL.app problem (no start or goal)
// and saves it with the voxel map it was built on (.vxr); voxprm roadmap info: what a file holds.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "command.h"
#include "output_paths.h"
#include "planner_options.h"
#include "report_fields.h"
#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"
#include "voxprm/core/names.h"
#include "voxprm/core/progress.h"
#include "voxprm/core/timer.h"
#include "voxprm/planning/stats_fields.h"
#include "voxprm/problem/problem.h"
#include "voxprm/problem/roadmap_file.h"

namespace voxprm::cli {
namespace {

constexpr std::uint64_t kDefaultSamples = 1000;

struct BuildOptions {
  std::string cfg;
  std::string out;
  // Integers as std::int64_t (planner_options.h); computeBuild copies them into `roadmap`.
  std::optional<std::int64_t> samples;
  std::optional<double> time_limit_s;
  std::string seed{"1"};  // parseSeed
  std::int64_t threads{2};
  std::int64_t neighbors{0};
  std::int64_t resolution{0};
  std::int64_t relaxation{-1};
  std::int64_t cycle_checks{RoadmapOptions::kDefaultCycleChecks};
  RoadmapOptions roadmap;  // its seed, threads, neighbors, resolution and relaxation: the above
  std::string connect{"component"};
  bool json{false};
};

std::string megabytes(std::uintmax_t bytes) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << static_cast<double>(bytes) / 1e6 << " MB";
  return s.str();
}

/// What roadmap build did.
struct BuildReport {
  PlannerRun run{};
  std::string out{}, connect{};
  double cycle_stretch{0.0};
  std::size_t components{0};
  /// The checker's counts over preparation (start and goal checks, the sampler) and growth.
  CheckCounters checks{};
  PlanStats stats{};  // the growth's (its preprocess_s: the preparation's wall time)
  double grow_s{0.0}, save_s{0.0}, time_s{0.0};
  std::uintmax_t file_bytes{0};
  bool voxel_map{false};  // the file holds the sampler's voxel map
};

void checkOptions(const BuildOptions& o) {
  if (o.time_limit_s) requireTimeLimit("--time-limit", *o.time_limit_s);
  // A roadmap's vertices have 32-bit ids, and every sample may become one.
  if (o.samples) requireInRange("--samples", *o.samples, {1, UINT32_MAX});
  (void)parseSeed("--seed", o.seed);
  requireThreadCount("--threads", o.threads);
  requireInRange("--neighbors", o.neighbors, {0, UINT32_MAX});
  if (o.resolution != 0) requireInRange("--resolution", o.resolution, kResolutionRange);
  if (o.relaxation != -1) requireInRange("--relaxation", o.relaxation, kRelaxationRange);
  requireKnown("planner", o.roadmap.planner, roadmapPlannerNames());
  requireKnown("--connect strategy", o.connect, {"all", "component"});
  requireRotationWeight(o.roadmap.neighbor_rotation_weight);
  requireZeroOrAtLeast("--cycles", o.roadmap.cycle_stretch, 1.0);
  requireInRange("--cycle-checks", o.cycle_checks, {1, 1000});
  requireKnown("sampler", o.roadmap.sampler.substr(0, o.roadmap.sampler.find(':')), samplerNames());
  requireOutputFile("--out", o.out);
}

/// Grows the roadmap and writes its file.
BuildReport computeBuild(const BuildOptions& o) {
  checkOptions(o);
  RoadmapOptions options = o.roadmap;
  options.seed = parseSeed("--seed", o.seed);
  options.threads = static_cast<unsigned>(o.threads);
  options.neighbors = static_cast<unsigned>(o.neighbors);
  options.resolution = static_cast<int>(o.resolution);
  options.relaxation = static_cast<int>(o.relaxation);
  options.cycle_checks = static_cast<unsigned>(o.cycle_checks);
  options.connection =
      o.connect == "all" ? ConnectionStrategy::kAllNearest : ConnectionStrategy::kPerComponent;
  const Problem pb = loadProblem(o.cfg);
  const Stopwatch wall;
  // --time-limit alone grows for that long; --samples (default 1000) stops at that many samples
  // or at the time limit (default: none).
  const bool by_time = o.time_limit_s && !o.samples;
  const auto target = static_cast<std::uint64_t>(o.samples.value_or(kDefaultSamples));
  Progress progress("roadmap samples", by_time ? 0 : target, !quiet() && !o.json);
  options.progress = &progress;
  ProblemRoadmap roadmap(pb, options);
  BuildReport r{
      .run = {pb.name, o.cfg, options.planner, options.sampler, options.seed, options.threads},
      .out = o.out,
      .connect = o.connect,
      .cycle_stretch = options.cycle_stretch};
  const double preprocess_s = wall.seconds();
  const Deadline deadline(o.time_limit_s ? *o.time_limit_s - preprocess_s
                                         : std::numeric_limits<double>::infinity());
  if (by_time)
    roadmap.planner().growFor(deadline, r.stats);
  else
    roadmap.planner().growTo(target, deadline, r.stats);
  progress.finish();
  r.grow_s = wall.seconds() - preprocess_s;
  r.stats.preprocess_s = preprocess_s;
  r.checks = roadmap.checker().counters();
  r.components = roadmap.planner().componentCount();
  r.voxel_map = roadmap.sampler().voxel_map != nullptr;
  const Stopwatch saving;
  writeOutput("--out", [&] { roadmap.save(o.out); });
  r.save_s = saving.seconds();
  r.file_bytes = std::filesystem::file_size(o.out);
  r.time_s = wall.seconds();
  return r;
}

void printJson(const BuildReport& r) {
  nlohmann::json j;
  putFields(j, r.run);
  j["out"] = r.out;
  j["connect"] = r.connect;
  j["cycles"] = r.cycle_stretch;
  j["components"] = r.components;
  putFields(j, r.checks);
  putFields(j, r.stats);
  putRoadmapAliases(j);
  j["grow_s"] = r.grow_s;
  j["save_s"] = r.save_s;
  j["time_s"] = r.time_s;
  j["file_bytes"] = r.file_bytes;
  j["voxel_map"] = r.voxel_map;
  std::cout << j.dump() << "\n";
}

void printText(const BuildReport& r) {
  std::cout << std::fixed << std::setprecision(3);
  printHeadline(r.run, " roadmap");
  std::cout << r.stats.roadmap_vertices << " vertices, " << r.stats.roadmap_edges << " edges, "
            << r.components << " components from " << r.stats.samples_drawn << " samples in "
            << r.grow_s << " s (preprocessing " << r.stats.preprocess_s << " s)\n";
  std::cout << "written to " << r.out << " (" << megabytes(r.file_bytes)
            << (r.voxel_map ? ", voxel map included" : "") << ") in " << r.save_s << " s\n";
}

int runBuild(const BuildOptions& o) {
  printReport(computeBuild(o), o.json);
  return kExitSolved;
}

/// What a roadmap file holds (its header: no poses, edges or voxels).
struct InfoReport {
  std::string file{};
  std::string cfg{}, planner{}, sampler{};
  std::uint64_t seed{0};
  double neighbor_rotation_weight{0.0};
  double cycle_stretch{0.0};
  unsigned landmarks{0};
  std::uint32_t version{0};
  std::uint64_t samples{0}, queries{0};
  std::size_t roadmap_vertices{0}, roadmap_edges{0};
  ProblemSignature signature{};
  std::optional<Vec3i> voxel_dims{};  // the stored voxel map's, when there is one
  double voxel_size_m{0.0};
};

InfoReport computeInfo(const std::string& file) {
  const RoadmapFile c = readRoadmapFile(file);
  InfoReport r{.file = file,
               .cfg = c.cfg_path,
               .planner = c.options.planner,
               .sampler = c.options.sampler,
               .seed = c.options.seed,
               .neighbor_rotation_weight = c.options.neighbor_rotation_weight,
               .cycle_stretch = c.options.cycle_stretch,
               .landmarks = c.landmark_count,
               .version = c.version,
               .samples = c.samples_drawn,
               .queries = c.queries_run,
               .roadmap_vertices = c.poses.size(),
               .roadmap_edges = c.edges.size(),
               .signature = c.signature};
  if (c.voxel_map) {
    r.voxel_dims = c.voxel_map->dims;
    r.voxel_size_m = c.voxel_map->voxel_size_m;
  }
  return r;
}

std::string hex(std::uint64_t h) {
  std::ostringstream o;
  o << "0x" << std::hex << std::setw(16) << std::setfill('0') << h;
  return o.str();
}

void printJson(const InfoReport& r) {
  nlohmann::json j;
  j["file"] = r.file;
  j["version"] = r.version;
  j["cfg"] = r.cfg;
  j["planner"] = r.planner;
  j["sampler"] = r.sampler;
  j["seed"] = r.seed;
  j["neighbor_rotation_weight"] = r.neighbor_rotation_weight;
  j["cycles"] = r.cycle_stretch;
  j["landmarks"] = r.landmarks;
  j["samples"] = r.samples;
  j["queries"] = r.queries;
  j["roadmap_vertices"] = r.roadmap_vertices;
  j["roadmap_edges"] = r.roadmap_edges;
  putRoadmapAliases(j);
  j["world_hash"] = hex(r.signature.world_hash);
  j["robot_hash"] = hex(r.signature.robot_hash);
  j["voxel_map"] = r.voxel_dims.has_value();
  std::cout << j.dump() << "\n";
}

void printText(const InfoReport& r) {
  std::cout << r.file << ": voxprm roadmap, version " << r.version << "\n"
            << "problem: " << (r.cfg.empty() ? "(built in code)" : r.cfg) << ", world "
            << hex(r.signature.world_hash) << ", robot " << hex(r.signature.robot_hash) << "\n"
            << r.planner << " with the " << r.sampler << " sampler, seed " << r.seed << ": "
            << r.roadmap_vertices << " vertices, " << r.roadmap_edges << " edges from " << r.samples
            << " samples, " << r.queries << " queries answered\n";
  std::cout << "useful cycles: ";
  if (r.cycle_stretch > 0)
    std::cout << "roadmap paths over " << r.cycle_stretch << " x the direct motion";
  else
    std::cout << "none";
  std::cout << "; graph search landmarks: " << r.landmarks << " per component\n";
  if (r.voxel_dims)
    std::cout << "voxel map " << r.voxel_dims->x() << " x " << r.voxel_dims->y() << " x "
              << r.voxel_dims->z() << " at " << r.voxel_size_m << " m\n";
}

int runInfo(const std::string& file, bool json) {
  printReport(computeInfo(file), json);
  return kExitSolved;
}

const Registrar reg(
    "roadmap", "Build a multi-query roadmap and save it (.vxr); show what a file holds", 25,
    [](CLI::App& sub) -> std::function<int()> {
      sub.require_subcommand(1);
      auto o = std::make_shared<BuildOptions>();
      CLI::App* build = sub.add_subcommand("build", "Grow a roadmap for a problem and save it");
      build->add_option("cfg", o->cfg, "OMPL.app problem (.cfg)")->required();
      build->add_option("--out", o->out, "the roadmap file to write (.vxr)")->required();
      build->add_option("--samples", o->samples,
                        "grow until this many samples were drawn (1..2^32 - 1; default 1000 "
                        "without --time-limit)");
      build->add_option(
          "--time-limit", o->time_limit_s,
          timeLimitHelp("seconds for everything after loading; alone, grow for that long"));
      build
          ->add_option("--planner", o->roadmap.planner,
                       "planner: " + joinNames(roadmapPlannerNames()))
          ->capture_default_str();
      build
          ->add_option("--sampler", o->roadmap.sampler,
                       "valid-state sampler: " + joinNames(samplerNames()) +
                           " (voxel samplers take settings: voxel:uniform=0.3,band=4)")
          ->capture_default_str();
      addSeedOption(*build, o->seed, "random seed");
      build->add_option("--threads", o->threads, threadsHelp("sampling and edge-check threads"))
          ->capture_default_str();
      build->add_option("--neighbors", o->neighbors,
                        "k nearest neighbours tried per vertex (0 = the planner's default; "
                        "0..2^32 - 1)");
      build
          ->add_option("--connect", o->connect,
                       "PRM: try all k nearest (all, as OMPL) or the nearest of each component "
                       "(component)")
          ->capture_default_str();
      addRotationWeightOption(*build, o->roadmap.neighbor_rotation_weight);
      build
          ->add_option("--cycles", o->roadmap.cycle_stretch,
                       "PRM per component: also join a new vertex to a neighbour of its own "
                       "component when the roadmap path between them is over this many times "
                       "the direct motion (useful cycles, e.g. 2: shorter paths, slower builds "
                       "and queries); 0 = none, a near-tree")
          ->capture_default_str();
      build
          ->add_option("--cycle-checks", o->cycle_checks,
                       "motions checked at most per new vertex and component by --cycles "
                       "(1..1000)")
          ->capture_default_str();
      build->add_option("--resolution", o->resolution,
                        "voxel samplers: grid cells along the bounds' longest axis (2..2048; "
                        "default: the sampler's own)");
      build->add_option("--relaxation", o->relaxation,
                        "voxel samplers: medial relaxation factor k (0..26)");
      build->add_flag("--json", o->json, "print one JSON object");
      build->footer(voxelSettingsFooter() + "\nExit status: 0 written, 2 bad input.");

      auto info_file = std::make_shared<std::string>();
      auto info_json = std::make_shared<bool>(false);
      CLI::App* info = sub.add_subcommand("info", "Show what a roadmap file holds");
      info->add_option("file", *info_file, "roadmap file (.vxr)")->required();
      info->add_flag("--json", *info_json, "print one JSON object");
      return [o, build, info_file, info_json]() {
        if (build->parsed()) return runBuild(*o);
        return runInfo(*info_file, *info_json);
      };
    });

}  // namespace
}  // namespace voxprm::cli
