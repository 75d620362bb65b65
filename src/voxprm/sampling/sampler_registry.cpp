#include "voxprm/sampling/sampler_registry.h"
#include "voxprm/core/names.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>

#include "voxprm/collision/certified_checker.h"
#include "voxprm/core/error.h"
#include "voxprm/geometry/sphere_tree.h"
#include "voxprm/sampling/baseline_samplers.h"
#include "voxprm/sampling/uniform_sampler.h"
#include "voxprm/sampling/voxel_sampler.h"

namespace voxprm {

namespace {

double optionNumber(const std::string& key, const std::string& value) {
  double v = 0;
  const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (value.empty() || ec != std::errc() || ptr != value.data() + value.size() || !std::isfinite(v))
    throw InputError("voxel sampler setting '" + key + "' has a non-numeric value '" + value + "'");
  return v;
}

// An integer setting: a whole number in [lo, hi], else the message names key and value.
int optionInteger(const std::string& key, const std::string& value, double v, int lo, int hi) {
  if (v != std::floor(v) || v < lo || v > hi)
    throw InputError("voxel sampler setting '" + key + "' must be a whole number in " +
                     std::to_string(lo) + ".." + std::to_string(hi) + ", got '" + value + "'");
  return static_cast<int>(v);
}

void applyOptions(VoxelSamplerConfig& cfg, const std::string& options) {
  bool gaussian_given = false, share_given = false, late_bridge_given = false;
  std::size_t start = 0;
  while (start < options.size()) {
    std::size_t end = options.find(',', start);
    if (end == std::string::npos) end = options.size();
    const std::string item = options.substr(start, end - start);
    start = end + 1;
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw InputError("voxel sampler setting '" + item + "' is not key=value");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    const double v = optionNumber(key, value);
    if (key == "resolution")
      cfg.cells_longest_axis = optionInteger(key, value, v, 2, 2048);
    else if (key == "relaxation")
      cfg.relaxation = optionInteger(key, value, v, 0, 26);
    else if (key == "band")
      cfg.band_width_voxels = v;
    else if (key == "alpha")
      cfg.clearance_alpha = v;
    else if (key == "uniform") {
      cfg.uniform_fraction = v;
      share_given = true;
    } else if (key == "gaussian") {
      cfg.gaussian_fraction = v;
      gaussian_given = share_given = true;
    } else if (key == "refine")
      cfg.refine_attempts = static_cast<unsigned>(optionInteger(key, value, v, 0, 1000));
    else if (key == "dither")
      cfg.dither_sigma_voxels = v;
    else if (key == "aligned")
      cfg.aligned_fraction = v;
    else if (key == "bridge") {
      cfg.bridge_fraction = v;
      share_given = true;
    } else if (key == "late_bridge") {
      cfg.late_bridge_fraction = v;
      late_bridge_given = true;
    } else if (key == "late_after")
      cfg.late_after = static_cast<std::uint64_t>(optionInteger(key, value, v, 1, 1 << 30));
    else if (key == "bridge_sigma")
      cfg.bridge_sigma_radii = v;
    else if (key == "bridge_near")
      cfg.bridge_near_radii = v;
    else if (key == "passage")
      cfg.passage_fraction = v;
    else if (key == "robot_aware")
      cfg.robot_aware = v != 0;
    else if (key == "border")
      cfg.border_as_obstacle = v != 0;
    else if (key == "triangles")
      cfg.triangle_verdicts = v != 0;
    else
      throw InputError(
          "unknown voxel sampler setting '" + key +
          "' (valid: resolution, relaxation, band, alpha, uniform, gaussian, refine, "
          "dither, aligned, bridge, late_bridge, late_after, bridge_sigma, bridge_near, passage, "
          "robot_aware, border, triangles)");
  }
  // A uniform share set alone takes the Gaussian share's room first ("voxel:uniform=1" is all
  // uniform), so that only explicit shares can over-fill the mixture.
  if (!gaussian_given && cfg.uniform_fraction >= 0 && cfg.uniform_fraction <= 1)
    cfg.gaussian_fraction = std::min(cfg.gaussian_fraction, 1.0 - cfg.uniform_fraction);
  // Mixture shares given without a late bridge share hold for the whole run.
  if (share_given && !late_bridge_given) cfg.late_bridge_fraction.reset();
  cfg.validate();
}

// The certifier's voxel map. The sampler's grid covers the space's bounds, where the reference
// point stays, but the robot reaches R beyond them, and world surfaces there are not in the
// sampler's field: near the grid's faces its clearance is then capped by the distance to the face
// (ClearanceCertifier's file comment), and robot spheres there are rarely certified. So when the
// world's reachable part sticks out of the sampler's grid, the certifier gets a map of its own
// over both, at the same voxel size, surfaces only (FCL tests surfaces, so no solid fill). Only
// for robots without triangle verdicts: with them, the poses near a face are settled without FCL
// anyway, and the second map costs about what the first did (7-10 ms on Easy, against a 20 ms
// solve). On Apartment (seeds 1-5) 1.5-1.9x fewer FCL calls, 4-10 % less time (measured). Kept
// to at most kMaxCertifierGrowth times the sampler's voxels and within the memory limit; else the
// sampler's map serves.
constexpr double kMaxCertifierGrowth = 4.0;

std::shared_ptr<const VoxelField> certifierMap(const VoxelGuide& guide, const SamplerContext& ctx,
                                               const VoxelSamplerConfig& cfg, bool triangles) {
  std::shared_ptr<const VoxelField> own = guide.sharedMap();
  const std::shared_ptr<const VoxelMap> dense = guide.denseMap();
  if (triangles || !dense) return own;  // a map kept elsewhere: no second map beside it
  const Aabb grid_box = own->grid().bounds();
  const Aabb reachable = ClearanceCertifier::reachableWorld(
      ctx.world.bounds(), ctx.checker.space().bounds(), guide.radii().circumscribed);
  if (grid_box.contains(reachable)) return own;
  // Half a voxel more on each side, so that the grid's rounding at its max faces cannot leave
  // the reachable world a hair outside it.
  const double h = own->voxelSize();
  Aabb box = grid_box;
  box.extend(reachable.min - Vec3::Constant(0.5 * h));
  box.extend(reachable.max + Vec3::Constant(0.5 * h));
  // The size before the grid: a grid too large for GridGeometry would throw.
  const Vec3 cells = (box.extent() / h).array().ceil();
  if (cells.prod() > kMaxCertifierGrowth * static_cast<double>(own->grid().voxelCount()))
    return own;
  VoxelConfig vc;
  vc.voxel_size_m = h;
  vc.fill_solid = false;
  vc.threads = cfg.threads;
  vc.memory_limit_bytes = cfg.memory_limit_bytes;
  std::optional<GridGeometry> grid;
  try {
    grid = voxelGridFor(box, vc);
  } catch (const InputError&) {
    return own;  // an axis too long for exact float distances: the sampler's map serves
  }
  // Both maps stay resident.
  if (voxelMapBytes(*grid, vc) + dense->stats().buffer_bytes > cfg.memory_limit_bytes) return own;
  return std::make_shared<const VoxelMap>(buildVoxelMap(ctx.world, box, vc));
}

template <class Sampler>
SamplerFactory simple() {
  return [](const SamplerContext&) {
    return PreparedSampler{
        [](const CollisionChecker& checker) { return std::make_unique<Sampler>(checker); }, nullptr,
        0, 0};
  };
}

SamplerFactory voxel(VoxelSamplerMode mode) {
  return [mode](const SamplerContext& ctx) {
    VoxelSamplerConfig cfg = VoxelSamplerConfig::forMode(mode);
    cfg.threads = ctx.threads;
    cfg.free_seeds_world = ctx.free_seeds_world;
    if (ctx.resolution > 0) cfg.cells_longest_axis = ctx.resolution;
    if (ctx.relaxation >= 0) cfg.relaxation = ctx.relaxation;
    applyOptions(cfg, ctx.options);
    const Aabb& bounds = ctx.checker.space().bounds();
    std::shared_ptr<const VoxelGuide> guide =
        VoxelGuide::build(ctx.world, ctx.robot, bounds, cfg, ctx.prebuilt_map);
    const std::string name = voxelModeName(mode);
    PreparedSampler out;
    out.make = [guide, name](const CollisionChecker& checker) {
      return std::make_unique<VoxelSampler>(checker, guide, name);
    };
    // Only the tuned sampler certifies: the report's samplers are reproduced as they were.
    if (mode == VoxelSamplerMode::kVoxel && guide->map().metric() == Metric::euclidean) {
      std::shared_ptr<const ContactTriangles> triangles =
          cfg.triangle_verdicts
              ? makeContactTriangles(ctx.robot, ctx.world, cfg.threads, cfg.memory_limit_bytes)
              : nullptr;
      out.certifier = std::make_shared<const ClearanceCertifier>(
          certifierMap(*guide, ctx, cfg, triangles != nullptr), guide->radii().circumscribed,
          ctx.world.bounds(),
          // Leaves of one voxel: measured best against half, two and four voxels and against
          // the root sphere alone (docs/benchmarks.md, "Robot sphere trees").
          buildSphereTree(ctx.robot, guide->map().voxelSize()), std::move(triangles), bounds);
    }
    out.medial_voxels = guide->medialVoxels();
    out.candidate_voxels = guide->candidates().size();
    out.voxel_map = guide->denseMap();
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

StateSamplerAllocator PreparedSampler::allocator(const CollisionChecker& checker) const {
  VOXPRM_DEMAND(make != nullptr, "allocator of a sampler that was not prepared");
  return [make = make, c = &checker] { return make(*c); };
}

BoundSampler::BoundSampler(const PreparedSampler& prepared, const CollisionChecker& base)
    : certified_(prepared.certifier
                     ? std::make_unique<const CertifiedChecker>(base, prepared.certifier)
                     : nullptr),
      checker_(certified_ ? certified_.get() : &base),
      allocator_(prepared.allocator(*checker_)) {}

StateSamplerAllocator makeSamplerAllocator(std::string_view name, const SamplerContext& context) {
  return prepareSampler(name, context).allocator(context.checker);
}

PreparedSampler prepareSampler(std::string_view full_name, const SamplerContext& context) {
  const auto colon = full_name.find(':');
  const std::string_view name = full_name.substr(0, colon);
  SamplerContext ctx = context;
  if (colon != std::string_view::npos) {
    if (name != "medial" && name != "medial-band" && name != "voxel")
      throw InputError("sampler '" + std::string(name) + "' takes no settings (got '" +
                       std::string(full_name) + "')");
    ctx.options = std::string(full_name.substr(colon + 1));
  }
  for (const auto& s : samplerRegistry())
    if (s.name == name) return s.factory(ctx);
  requireKnown("sampler", name, samplerNames());
  VOXPRM_DEMAND(false, "requireKnown accepted a sampler that is not in the registry");
}

}  // namespace voxprm
