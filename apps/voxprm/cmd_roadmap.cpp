// voxprm roadmap build: grows a multi-query roadmap for an OMPL.app problem (no start or goal)
// and saves it with the voxel map it was built on (.vxr); voxprm roadmap info: what a file holds.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "command.h"
#include "planner_options.h"
#include "voxprm/core/error.h"
#include "voxprm/core/names.h"
#include "voxprm/core/progress.h"
#include "voxprm/core/timer.h"
#include "voxprm/problem/problem.h"
#include "voxprm/problem/roadmap_file.h"

namespace voxprm::cli {
namespace {

constexpr std::uint64_t kDefaultSamples = 1000;

struct BuildOptions {
  std::string cfg;
  std::string out;
  std::optional<std::uint64_t> samples;
  std::optional<double> time_limit_s;
  RoadmapOptions roadmap;
  std::string connect{"component"};
  bool json{false};
};

std::string megabytes(std::uintmax_t bytes) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << static_cast<double>(bytes) / 1e6 << " MB";
  return s.str();
}

int runBuild(BuildOptions& o) {
  if (o.time_limit_s && !(*o.time_limit_s > 0.0 && std::isfinite(*o.time_limit_s))) {
    std::ostringstream m;
    m << "--time-limit: must be a positive number of seconds, got " << *o.time_limit_s;
    throw InputError(m.str());
  }
  if (o.samples && *o.samples == 0) throw InputError("--samples: must be at least 1, got 0");
  if (o.roadmap.threads == 0) throw InputError("--threads: must be at least 1, got 0");
  if (o.roadmap.resolution != 0 && (o.roadmap.resolution < 2 || o.roadmap.resolution > 2048))
    throw InputError("--resolution: must be in 2..2048, got " +
                     std::to_string(o.roadmap.resolution));
  if (o.roadmap.relaxation != -1 && (o.roadmap.relaxation < 0 || o.roadmap.relaxation > 26))
    throw InputError("--relaxation: must be in 0..26, got " + std::to_string(o.roadmap.relaxation));
  requireKnown("planner", o.roadmap.planner, plannerNames());
  requireKnown("--connect strategy", o.connect, {"all", "component"});
  requireRotationWeight(o.roadmap.neighbor_rotation_weight);
  o.roadmap.connection =
      o.connect == "all" ? ConnectionStrategy::kAllNearest : ConnectionStrategy::kPerComponent;
  requireKnown("sampler", o.roadmap.sampler.substr(0, o.roadmap.sampler.find(':')), samplerNames());

  const Problem pb = loadProblem(o.cfg);
  const Stopwatch wall;
  // --time-limit alone grows for that long; --samples (default 1000) stops at that many samples
  // or at the time limit (default: none).
  const bool by_time = o.time_limit_s && !o.samples;
  const std::uint64_t target = o.samples.value_or(kDefaultSamples);
  Progress progress("roadmap samples", by_time ? 0 : target, !quiet() && !o.json);
  o.roadmap.progress = &progress;
  ProblemRoadmap roadmap(pb, o.roadmap);
  const double preprocess_s = wall.seconds();
  const Deadline deadline(o.time_limit_s ? *o.time_limit_s - preprocess_s : 1e9);
  PlanStats stats;
  if (by_time)
    roadmap.planner().growFor(deadline, stats);
  else
    roadmap.planner().growTo(target, deadline, stats);
  progress.finish();
  const double grow_s = wall.seconds() - preprocess_s;
  const Stopwatch saving;
  roadmap.save(o.out);
  const double save_s = saving.seconds();
  const RoadmapPlanner& planner = roadmap.planner();
  const std::size_t components = planner.componentCount();
  const std::uintmax_t bytes = std::filesystem::file_size(o.out);

  if (o.json) {
    nlohmann::json j;
    j["problem"] = pb.name;
    j["cfg"] = o.cfg;
    j["out"] = o.out;
    j["planner"] = o.roadmap.planner;
    j["sampler"] = o.roadmap.sampler;
    j["seed"] = o.roadmap.seed;
    j["connect"] = o.connect;
    j["threads"] = o.roadmap.threads;
    j["samples"] = planner.samplesDrawn();
    j["vertices"] = planner.roadmap().vertexCount();
    j["edges"] = planner.roadmap().edgeCount();
    j["components"] = components;
    j["preprocess_s"] = preprocess_s;
    j["grow_s"] = grow_s;
    j["save_s"] = save_s;
    j["time_s"] = wall.seconds();
    j["file_bytes"] = bytes;
    j["voxel_map"] = roadmap.sampler().voxel_map != nullptr;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << std::fixed << std::setprecision(3);
    std::cout << pb.name << ": " << o.roadmap.planner << " roadmap with the " << o.roadmap.sampler
              << " sampler, seed " << o.roadmap.seed << ", " << o.roadmap.threads << " thread(s)\n";
    std::cout << planner.roadmap().vertexCount() << " vertices, " << planner.roadmap().edgeCount()
              << " edges, " << components << " components from " << planner.samplesDrawn()
              << " samples in " << grow_s << " s (preprocessing " << preprocess_s << " s)\n";
    std::cout << "written to " << o.out << " (" << megabytes(bytes)
              << (roadmap.sampler().voxel_map ? ", voxel map included" : "") << ") in " << save_s
              << " s\n";
  }
  return kExitSolved;
}

int runInfo(const std::string& file, bool json) {
  const RoadmapFile c = readRoadmapFile(file);
  const ProblemSignature& s = c.signature;
  auto hex = [](std::uint64_t h) {
    std::ostringstream o;
    o << "0x" << std::hex << std::setw(16) << std::setfill('0') << h;
    return o.str();
  };
  if (json) {
    nlohmann::json j;
    j["file"] = file;
    j["version"] = kRoadmapFileVersion;
    j["cfg"] = c.cfg_path;
    j["planner"] = c.options.planner;
    j["sampler"] = c.options.sampler;
    j["seed"] = c.options.seed;
    j["neighbor_rotation_weight"] = c.options.neighbor_rotation_weight;
    j["samples"] = c.samples_drawn;
    j["queries"] = c.queries_run;
    j["vertices"] = c.poses.size();
    j["edges"] = c.edges.size();
    j["world_hash"] = hex(s.world_hash);
    j["robot_hash"] = hex(s.robot_hash);
    j["voxel_map"] = c.voxel_map.has_value();
    std::cout << j.dump() << "\n";
    return kExitSolved;
  }
  std::cout << file << ": voxprm roadmap, version " << kRoadmapFileVersion << "\n"
            << "problem: " << (c.cfg_path.empty() ? "(built in code)" : c.cfg_path) << ", world "
            << hex(s.world_hash) << ", robot " << hex(s.robot_hash) << "\n"
            << c.options.planner << " with the " << c.options.sampler << " sampler, seed "
            << c.options.seed << ": " << c.poses.size() << " vertices, " << c.edges.size()
            << " edges from " << c.samples_drawn << " samples, " << c.queries_run
            << " queries answered\n";
  if (c.voxel_map)
    std::cout << "voxel map " << c.voxel_map->dims.x() << " x " << c.voxel_map->dims.y() << " x "
              << c.voxel_map->dims.z() << " at " << c.voxel_map->voxel_size_m << " m\n";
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
                        "grow until this many samples were drawn (default 1000 without "
                        "--time-limit)");
      build->add_option("--time-limit", o->time_limit_s,
                        "seconds for everything after loading; alone, grow for that long");
      build->add_option("--planner", o->roadmap.planner, "planner: " + joinNames(plannerNames()))
          ->capture_default_str();
      build
          ->add_option("--sampler", o->roadmap.sampler,
                       "valid-state sampler: " + joinNames(samplerNames()) +
                           " (voxel samplers take settings: voxel:uniform=0.3,band=4)")
          ->capture_default_str();
      build->add_option("--seed", o->roadmap.seed, "random seed")->capture_default_str();
      build->add_option("--threads", o->roadmap.threads, "sampling and edge-check threads")
          ->capture_default_str();
      build->add_option("--neighbors", o->roadmap.neighbors,
                        "k nearest neighbours tried per vertex (0 = the planner's default)");
      build
          ->add_option("--connect", o->connect,
                       "PRM: try all k nearest (all, as OMPL) or the nearest of each component "
                       "(component)")
          ->capture_default_str();
      addRotationWeightOption(*build, o->roadmap.neighbor_rotation_weight);
      build->add_option("--resolution", o->roadmap.resolution,
                        "voxel samplers: grid cells along the bounds' longest axis");
      build->add_option("--relaxation", o->roadmap.relaxation,
                        "voxel samplers: medial relaxation factor k (0..26)");
      build->add_flag("--json", o->json, "print one JSON object");
      build->footer("Exit status: 0 written, 2 bad input.");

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
