#include "voxprm/sampling/sampler_registry.h"
#include "voxprm/core/names.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <sstream>
#include <utility>

#include "voxprm/collision/certified_checker.h"
#include "voxprm/core/error.h"
#include "voxprm/core/memory.h"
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

const VoxelSamplerSetting& settingNamed(const std::string& key) {
  const auto settings = voxelSamplerSettings();
  const auto it = std::find_if(settings.begin(), settings.end(),
                               [&](const VoxelSamplerSetting& s) { return s.key == key; });
  if (it != settings.end()) return *it;
  std::vector<std::string> keys;
  for (const VoxelSamplerSetting& s : settings) keys.emplace_back(s.key);
  requireKnown("voxel sampler setting", key, keys);
  VOXPRM_DEMAND(false, "requireKnown accepted an unknown voxel sampler setting");
}

void applyOptions(VoxelSamplerConfig& cfg, const std::string& options) {
  std::vector<VoxelSamplerSetting::Field> given;
  std::vector<std::string> given_items;  // as typed, beside `given`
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
    const VoxelSamplerSetting& setting = settingNamed(key);
    // A setting given twice is refused, as a cfg key is: which of the two was meant is unknown.
    if (const auto at = std::find(given.begin(), given.end(), setting.field); at != given.end())
      throw InputError("voxel sampler setting '" + key + "' is given twice: '" +
                       given_items[static_cast<std::size_t>(at - given.begin())] + "' and '" +
                       item + "'");
    const double v = optionNumber(key, value);
    setting.check(v);
    setting.set(cfg, v);
    given.push_back(setting.field);
    given_items.push_back(item);
  }
  const auto was_given = [&](const VoxelSamplerSetting::Field& f) {
    return std::find(given.begin(), given.end(), f) != given.end();
  };
  using C = VoxelSamplerConfig;
  // A uniform share set alone takes the Gaussian share's room first ("voxel:uniform=1" is all
  // uniform), so that only explicit shares can over-fill the mixture.
  if (!was_given(&C::gaussian_fraction))
    cfg.gaussian_fraction = std::min(cfg.gaussian_fraction, 1.0 - cfg.uniform_fraction);
  // Mixture shares given without a late bridge share hold for the whole run.
  const bool share_given = was_given(&C::uniform_fraction) || was_given(&C::gaussian_fraction) ||
                           was_given(&C::bridge_fraction);
  if (share_given && !was_given(&C::late_bridge_fraction)) cfg.late_bridge_fraction.reset();
  cfg.validate();
}

// The certifier's voxel map. The sampler's grid covers the space's bounds, where the reference
// point stays, but the robot reaches R beyond them, and world surfaces there are not in the
// sampler's field: near the grid's faces its clearance is then capped by the distance to the face
// (ClearanceCertifier's file comment), and robot spheres there are rarely certified. So when the
// world's reachable part sticks out of the sampler's grid, the certifier gets a map of its own
// over both, at the same voxel size, surfaces only (FCL tests surfaces, so no solid fill). Only
// for robots without triangle verdicts: with them, the poses near a face are settled without FCL
// anyway, and the second map costs about what the first did (figures: docs/benchmarks.md,
// "Certifier reach and valid edge ends"). Kept to at most kMaxCertifierGrowth times the
// sampler's voxels and within the memory limit; else the sampler's map serves. A map kept
// elsewhere (VoxelGuide::fromField) gets no second map.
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
  // Both maps stay resident; the sampler's map is already allocated (an address-space limit
  // counts it as used).
  if (voxelMapBytes(*grid, vc) + dense->stats().buffer_bytes > cfg.memory_limit_bytes ||
      voxelMapBytes(*grid, vc) > memoryBudgetBytes(cfg.memory_limit_bytes))
    return own;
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

std::string voxelSamplerSettingsHelp() {
  const auto settings = voxelSamplerSettings();
  std::size_t key_width = 0, values_width = 0;
  for (const VoxelSamplerSetting& s : settings) {
    key_width = std::max(key_width, s.key.size());
    values_width = std::max(values_width, s.values().size());
  }
  const VoxelSamplerMode modes[] = {VoxelSamplerMode::kVoxel, VoxelSamplerMode::kMedial,
                                    VoxelSamplerMode::kMedialBand};
  std::ostringstream out;
  for (const VoxelSamplerSetting& s : settings) {
    out << "  " << s.key << std::string(key_width - s.key.size() + 2, ' ') << s.values()
        << std::string(values_width - s.values().size() + 2, ' ') << s.help << " (default";
    // Each mode's default, modes with the same one together: "voxel 80, medial and medial-band
    // 128", or one value for all.
    std::vector<std::pair<std::string, std::string>> by_value;  // value, modes
    for (const VoxelSamplerMode mode : modes) {
      const std::optional<double> v = s.get(VoxelSamplerConfig::forMode(mode));
      std::ostringstream text;
      if (v)
        text << *v;
      else
        text << "unset";
      const auto it = std::find_if(by_value.begin(), by_value.end(),
                                   [&](const auto& e) { return e.first == text.str(); });
      if (it == by_value.end())
        by_value.emplace_back(text.str(), voxelModeName(mode));
      else
        it->second += " and " + voxelModeName(mode);
    }
    if (by_value.size() == 1) {
      out << " " << by_value.front().first;
    } else {
      for (std::size_t i = 0; i < by_value.size(); ++i)
        out << (i == 0 ? " " : ", ") << by_value[i].second << " " << by_value[i].first;
    }
    out << ")\n";
  }
  return out.str();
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
