// voxprm density: where each sampler puts its samples, as a function of clearance - the
// report's claim (narrow passages get dense samples, open space few) as a picture and a table.
// For each sampler, N valid samples are drawn; each falls in a voxel of the problem's Euclidean
// distance field. The density at clearance c is the share of samples whose voxel clearance is in
// c's bin divided by the share of free voxels in that bin: 1 means "as uniform in the free
// workspace", above 1 over-sampled, below 1 under-sampled. The samplers draw as at a run's
// start (no StateSampler::beginBatch), so the voxel sampler's late bridge share does not show.
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command.h"
#include "output_paths.h"
#include "planner_options.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/core/names.h"
#include "voxprm/problem/problem.h"
#include "voxprm/sampling/sampler_registry.h"
#include "voxprm/viz/plot.h"
#include "voxprm/voxel/voxel_map.h"

namespace voxprm::cli {
namespace {

struct DensityOptions {
  std::string cfg;
  std::vector<std::string> samplers{"uniform", "gaussian",    "bridge", "obstacle",
                                    "medial",  "medial-band", "voxel"};
  // Integers as std::int64_t (planner_options.h); checkOptions puts them in range.
  std::int64_t samples{2000};
  std::int64_t bins{24};
  std::int64_t resolution{128};
  std::string seed{"1"};  // parseSeed
  std::string out{"density.png"};
  bool json{false};
};

/// Where each sampler put its samples.
struct DensityReport {
  std::string problem{};  // the problem's name
  std::string out{};      // the plot written
  double max_clearance_m{0.0};
  std::vector<double> bin_centres_m{};  // clearance at each bin's middle
  struct Sampler {
    std::string name{};
    int valid_samples{0};           // of those drawn, the ones in a free voxel
    std::vector<double> density{};  // per bin, relative to uniform in the free voxels
  };
  std::vector<Sampler> samplers{};
};

void checkOptions(const DensityOptions& o) {
  requireInRange("--samples", o.samples, {1, INT32_MAX});
  requireInRange("--bins", o.bins, {2, 1000});
  requireInRange("--resolution", o.resolution, kResolutionRange);
  (void)parseSeed("--seed", o.seed);
  // A sampler name may carry settings ("voxel:uniform=0.3"); prepareSampler checks those.
  for (const auto& name : o.samplers)
    requireKnown("sampler", name.substr(0, name.find(':')), samplerNames(), "--samplers: ");
  requireOutputFile("--out", o.out);
}

/// Draws every sampler's samples, bins them by clearance and writes the plot.
DensityReport computeDensity(const DensityOptions& o) {
  checkOptions(o);
  const Problem pb = loadProblem(o.cfg);
  const Se3Space space(pb.bounds);
  const MeshChecker checker(pb.robot, pb.world, space);
  VoxelConfig vc;
  vc.cells_longest_axis = static_cast<int>(o.resolution);
  const int bins = static_cast<int>(o.bins);
  const int samples = static_cast<int>(o.samples);
  vc.free_seeds_world = {pb.start.p, pb.goal.p};
  const VoxelMap map = buildVoxelMap(pb.world, pb.bounds, vc);
  const double cmax = map.stats().max_clearance_m;
  if (!(cmax > 0 && std::isfinite(cmax)))
    throw InputError(o.cfg + ": the world has no obstacle inside the bounds");
  const auto bin = [&](double c) { return std::min(bins - 1, static_cast<int>(c / cmax * bins)); };
  std::vector<double> free_share(bins, 0.0);
  std::size_t free_count = 0;
  for (std::size_t id = 0; id < map.grid().voxelCount(); ++id)
    if (!map.occupied(id)) {
      free_share[bin(map.distance()[id])] += 1;
      ++free_count;
    }
  for (double& f : free_share) f /= static_cast<double>(free_count);

  DensityReport r{.problem = pb.name, .out = o.out, .max_clearance_m = cmax};
  for (int b = 0; b < bins; ++b) r.bin_centres_m.push_back((b + 0.5) * cmax / bins);
  std::vector<LineSeries> series;
  for (const auto& name : o.samplers) {
    const SamplerContext ctx{checker, pb.robot, pb.world, 2, {pb.start.p, pb.goal.p}};
    const PreparedSampler prepared = prepareSampler(name, ctx);
    auto sampler = prepared.allocator(checker)();
    const Rng root(parseSeed("--seed", o.seed));
    std::vector<double> share(bins, 0.0);
    int valid = 0;
    for (int i = 0; i < samples; ++i) {
      Rng rng = root.fork(static_cast<std::uint64_t>(i));
      Pose x;
      if (!sampler->sample(rng, x)) continue;
      const auto id = map.grid().linearAt(x.p);
      if (!id || map.occupied(*id)) continue;  // inside an obstacle's voxel: no clearance
      share[bin(map.distance()[*id])] += 1;
      ++valid;
    }
    DensityReport::Sampler s{.name = name, .valid_samples = valid};
    for (int b = 0; b < bins; ++b)
      s.density.push_back(valid > 0 && free_share[b] > 0 ? share[b] / valid / free_share[b] : 0);
    series.push_back({name, r.bin_centres_m, s.density});
    r.samplers.push_back(std::move(s));
  }
  const std::string png = renderLinePlotPng(series, pb.name + ": sample density vs clearance",
                                            "clearance of the sample's voxel (world units)",
                                            "density relative to uniform");
  writeOutput("--out", [&] { writeFileAtomic(o.out, png); });
  return r;
}

void printJson(const DensityReport& r) {
  nlohmann::json samplers = nlohmann::json::array();
  for (const auto& s : r.samplers)
    samplers.push_back(
        {{"name", s.name}, {"valid_samples", s.valid_samples}, {"density", s.density}});
  const nlohmann::json j{{"problem", r.problem},
                         {"out", r.out},
                         {"max_clearance_m", r.max_clearance_m},
                         {"bin_centres_m", r.bin_centres_m},
                         {"samplers", samplers}};
  std::cout << j.dump() << "\n";
}

/// A Markdown table: every sampler's density at about six of the bins.
void printText(const DensityReport& r) {
  const int bins = static_cast<int>(r.bin_centres_m.size());
  const int step = std::max(1, bins / 6);
  std::ostringstream table;
  table << "| sampler | valid samples |";
  for (int b = 0; b < bins; b += step)
    table << " c=" << std::setprecision(3) << r.bin_centres_m[b] << " |";
  table << "\n|---|---|";
  for (int b = 0; b < bins; b += step) table << "---|";
  table << "\n";
  for (const auto& s : r.samplers) {
    table << "| " << s.name << " | " << s.valid_samples << " |";
    for (int b = 0; b < bins; b += step)
      table << " " << std::setprecision(3) << s.density[b] << " |";
    table << "\n";
  }
  std::cout << table.str() << "wrote " << r.out << "\n";
}

int runDensity(const DensityOptions& o) {
  printReport(computeDensity(o), o.json);
  return kExitSolved;
}

const Registrar reg(
    "density", "Plot where each sampler puts its samples against clearance", 45,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<DensityOptions>();
      sub.add_option("cfg", o->cfg, "OMPL.app problem (.cfg)")->required();
      sub.add_option("--samplers", o->samplers, "samplers (space-separated)");
      sub.add_option("--samples", o->samples, "samples per sampler (1..2^31 - 1)")
          ->capture_default_str();
      sub.add_option("--bins", o->bins, "clearance bins (2..1000)")->capture_default_str();
      sub.add_option("--resolution", o->resolution,
                     "distance-field cells along the longest axis (2..2048)")
          ->capture_default_str();
      addSeedOption(sub, o->seed, "random seed");
      sub.add_option("--out", o->out, "PNG file")->capture_default_str();
      sub.add_flag("--json", o->json, "print one JSON object");
      return [o] { return runDensity(*o); };
    });

}  // namespace
}  // namespace voxprm::cli
