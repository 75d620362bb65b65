#include "voxprm/sampling/sampler_registry.h"

#include "voxprm/core/error.h"
#include "voxprm/sampling/baseline_samplers.h"
#include "voxprm/sampling/uniform_sampler.h"
#include "voxprm/sampling/voxel_sampler.h"

namespace voxprm {

namespace {

template <class Sampler>
SamplerFactory simple() {
  return [](const SamplerContext& ctx) {
    const CollisionChecker* checker = &ctx.checker;
    return PreparedSampler{[checker] { return std::make_unique<Sampler>(*checker); }, nullptr, 0,
                           0};
  };
}

SamplerFactory voxel(VoxelSamplerMode mode) {
  return [mode](const SamplerContext& ctx) {
    VoxelSamplerConfig cfg = VoxelSamplerConfig::forMode(mode);
    cfg.threads = ctx.threads;
    cfg.free_seeds_world = ctx.free_seeds_world;
    if (ctx.resolution > 0) cfg.cells_longest_axis = ctx.resolution;
    if (ctx.relaxation >= 0) cfg.relaxation = ctx.relaxation;
    const Aabb& bounds = ctx.checker.space().bounds();
    std::shared_ptr<const VoxelGuide> guide = VoxelGuide::build(ctx.world, ctx.robot, bounds, cfg);
    const CollisionChecker* checker = &ctx.checker;
    const std::string name = voxelModeName(mode);
    PreparedSampler out;
    out.allocator = [checker, guide, name] {
      return std::make_unique<VoxelSampler>(*checker, guide, name);
    };
    // Only the tuned sampler certifies: the report's samplers are reproduced as they were.
    if (mode == VoxelSamplerMode::kVoxel && guide->map().metric() == Metric::euclidean)
      out.certifier = std::make_shared<const ClearanceCertifier>(
          guide->sharedMap(), guide->radii().circumscribed, ctx.world.bounds());
    out.medial_voxels = guide->medialVoxels();
    out.candidate_voxels = guide->candidates().size();
    return out;
  };
}

}  // namespace

const std::vector<SamplerInfo>& samplerRegistry() {
  static const std::vector<SamplerInfo> registry = {
      {"uniform", "uniform position in the bounds and uniform rotation (OMPL's uniform sampler)",
       simple<UniformSampler>()},
      {"gaussian", "Gaussian sampling near obstacles (Boor et al. 1999; OMPL's Gaussian)",
       simple<GaussianSampler>()},
      {"bridge", "bridge test for narrow passages (Hsu et al. 2003; OMPL's bridge test)",
       simple<BridgeSampler>()},
      {"obstacle", "obstacle-based sampling (Amato et al. 1998; OMPL's obstacle-based)",
       simple<ObstacleBasedSampler>()},
      {"maxclear", "best clearance of a few uniform samples (OMPL's maximize-clearance)",
       simple<MaxClearanceSampler>()},
      {"medial", "the report's sampler: medial voxels, dithered, thinned by clearance",
       voxel(VoxelSamplerMode::kMedial)},
      {"medial-band", "voxels within a band of the medial axis (the report's fuzzy band)",
       voxel(VoxelSamplerMode::kMedialBand)},
      {"voxel", "tuned default: medial band, robot-aware, uniform mixture, local refinement",
       voxel(VoxelSamplerMode::kVoxel)},
  };
  return registry;
}

std::vector<std::string> samplerNames() {
  std::vector<std::string> names;
  for (const auto& s : samplerRegistry()) names.push_back(s.name);
  return names;
}

StateSamplerAllocator makeSamplerAllocator(std::string_view name, const SamplerContext& context) {
  return prepareSampler(name, context).allocator;
}

PreparedSampler prepareSampler(std::string_view name, const SamplerContext& context) {
  for (const auto& s : samplerRegistry())
    if (s.name == name) return s.factory(context);
  std::string valid;
  for (const auto& n : samplerNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError("unknown sampler '" + std::string(name) + "' (valid: " + valid + ")");
}

}  // namespace voxprm
