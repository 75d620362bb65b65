// voxprm density: where each sampler puts its samples, as a function of clearance - the
// report's claim (narrow passages get dense samples, open space few) as a picture and a table.
// For each sampler, N valid samples are drawn; each falls in a voxel of the problem's Euclidean
// distance field. The density at clearance c is the share of samples whose voxel clearance is in
// c's bin divided by the share of free voxels in that bin: 1 means "as uniform in the free
// workspace", above 1 over-sampled, below 1 under-sampled. The samplers draw as at a run's
// start (no StateSampler::beginBatch), so the voxel sampler's late bridge share does not show.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "command.h"
#include "output_paths.h"
#include "voxprm/collision/mesh_checker.h"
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
  int samples{2000};
  int bins{24};
  int resolution{128};
  std::uint64_t seed{1};
  std::string out{"density.png"};
};

int runDensity(const DensityOptions& o) {
  if (o.samples < 1)
    throw InputError("--samples: must be at least 1, got " + std::to_string(o.samples));
  if (o.bins < 2 || o.bins > 1000)
    throw InputError("--bins: must be in 2..1000, got " + std::to_string(o.bins));
  if (o.resolution < 2 || o.resolution > 2048)
    throw InputError("--resolution: must be in 2..2048, got " + std::to_string(o.resolution));
  // A sampler name may carry settings ("voxel:uniform=0.3"); prepareSampler checks those.
  for (const auto& name : o.samplers)
    requireKnown("sampler", name.substr(0, name.find(':')), samplerNames(), "--samplers: ");
  requireOutputFile("--out", o.out);
  const Problem pb = loadProblem(o.cfg);
  const Se3Space space(pb.bounds);
  const MeshChecker checker(pb.robot, pb.world, space);
  VoxelConfig vc;
  vc.cells_longest_axis = o.resolution;
  vc.free_seeds_world = {pb.start.p, pb.goal.p};
  const VoxelMap map = buildVoxelMap(pb.world, pb.bounds, vc);
  const double cmax = map.stats().max_clearance_m;
  if (!(cmax > 0 && std::isfinite(cmax)))
    throw InputError(o.cfg + ": the world has no obstacle inside the bounds");
  const auto bin = [&](double c) {
    return std::min(o.bins - 1, static_cast<int>(c / cmax * o.bins));
  };
  std::vector<double> free_share(o.bins, 0.0);
  std::size_t free_count = 0;
  for (std::size_t id = 0; id < map.grid().voxelCount(); ++id)
    if (!map.occupied(id)) {
      free_share[bin(map.distance()[id])] += 1;
      ++free_count;
    }
  for (double& f : free_share) f /= static_cast<double>(free_count);

  std::vector<LineSeries> series;
  std::ostringstream table;
  table << "| sampler | valid samples |";
  for (int b = 0; b < o.bins; b += std::max(1, o.bins / 6))
    table << " c=" << std::setprecision(3) << (b + 0.5) * cmax / o.bins << " |";
  table << "\n|---|---|";
  for (int b = 0; b < o.bins; b += std::max(1, o.bins / 6)) table << "---|";
  table << "\n";
  for (const auto& name : o.samplers) {
    const SamplerContext ctx{checker, pb.robot, pb.world, 2, {pb.start.p, pb.goal.p}};
    const PreparedSampler prepared = prepareSampler(name, ctx);
    auto sampler = prepared.allocator(checker)();
    const Rng root(o.seed);
    std::vector<double> share(o.bins, 0.0);
    int valid = 0;
    for (int i = 0; i < o.samples; ++i) {
      Rng rng = root.fork(static_cast<std::uint64_t>(i));
      Pose x;
      if (!sampler->sample(rng, x)) continue;
      const auto id = map.grid().linearAt(x.p);
      if (!id || map.occupied(*id)) continue;  // inside an obstacle's voxel: no clearance
      share[bin(map.distance()[*id])] += 1;
      ++valid;
    }
    LineSeries s{name, {}, {}};
    table << "| " << name << " | " << valid << " |";
    for (int b = 0; b < o.bins; ++b) {
      const double density = valid > 0 && free_share[b] > 0 ? share[b] / valid / free_share[b] : 0;
      s.x.push_back((b + 0.5) * cmax / o.bins);
      s.y.push_back(density);
      if (b % std::max(1, o.bins / 6) == 0) table << " " << std::setprecision(3) << density << " |";
    }
    table << "\n";
    series.push_back(std::move(s));
  }
  writeFileAtomic(o.out, renderLinePlotPng(series, pb.name + ": sample density vs clearance",
                                           "clearance of the sample's voxel (m)",
                                           "density relative to uniform"));
  std::cout << table.str() << "wrote " << o.out << "\n";
  return kExitSolved;
}

const Registrar reg(
    "density", "Plot where each sampler puts its samples against clearance", 45,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<DensityOptions>();
      sub.add_option("cfg", o->cfg, "OMPL.app problem (.cfg)")->required();
      sub.add_option("--samplers", o->samplers, "samplers (space-separated)");
      sub.add_option("--samples", o->samples, "samples per sampler")->capture_default_str();
      sub.add_option("--bins", o->bins, "clearance bins")->capture_default_str();
      sub.add_option("--resolution", o->resolution, "distance-field cells along the longest axis")
          ->capture_default_str();
      sub.add_option("--seed", o->seed, "random seed")->capture_default_str();
      sub.add_option("--out", o->out, "PNG file")->capture_default_str();
      return [o] { return runDensity(*o); };
    });

}  // namespace
}  // namespace voxprm::cli
