#pragma once
// Report fields several commands share, and how they print.
#include <cstdint>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "voxprm/planning/stats_fields.h"

namespace voxprm::cli {

/// The problem and the planner's settings of a plan or roadmap build run, as its report shows
/// them.
struct PlannerRun {
  std::string problem{};  // the problem's name
  std::string cfg{}, planner{}, sampler{};
  std::uint64_t seed{0};
  unsigned threads{0};
};

/// Sets j's "problem", "cfg", "planner", "sampler", "seed" and "threads".
inline void putFields(nlohmann::json& j, const PlannerRun& run) {
  j["problem"] = run.problem;
  j["cfg"] = run.cfg;
  j["planner"] = run.planner;
  j["sampler"] = run.sampler;
  j["seed"] = run.seed;
  j["threads"] = run.threads;
}

/// "<problem>: <planner><what> with the <sampler> sampler, seed <seed>, <threads> thread(s)".
inline void printHeadline(const PlannerRun& run, std::string_view what) {
  std::cout << run.problem << ": " << run.planner << what << " with the " << run.sampler
            << " sampler, seed " << run.seed << ", " << run.threads << " thread(s)\n";
}

/// The roadmap's size under its old names "vertices" and "edges" beside roadmap_vertices and
/// roadmap_edges, for one release (README.md, "Changes"). @pre j has both
inline void putRoadmapAliases(nlohmann::json& j) {
  putAlias(j, "vertices", "roadmap_vertices");
  putAlias(j, "edges", "roadmap_edges");
}

}  // namespace voxprm::cli
