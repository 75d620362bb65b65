#include "voxprm/sampling/voxel_sampler.h"

#include <algorithm>
#include <cmath>
#include <new>
#include <numbers>
#include <type_traits>

#include "voxprm/core/error.h"
#include "voxprm/core/memory.h"
#include "voxprm/core/timer.h"

namespace voxprm {

namespace {
/// A rotation about a random axis: tangent components N(0, sigma) each (the local refinement's
/// and the aligned rotations' tilt).
Quat randomTilt(Rng& rng, double sigma) {
  const Vec3 w(sigma * rng.normal(), sigma * rng.normal(), sigma * rng.normal());
  const double theta = w.norm();
  return theta > 0 ? Quat(Eigen::AngleAxisd(theta, w / theta)) : Quat::Identity();
}
}  // namespace

std::string voxelModeName(VoxelSamplerMode mode) {
  switch (mode) {
    case VoxelSamplerMode::kMedial:
      return "medial";
    case VoxelSamplerMode::kMedialBand:
      return "medial-band";
    case VoxelSamplerMode::kVoxel:
      return "voxel";
  }
  return "voxel";
}

namespace {

/// The report's sampler (medial, medial-band): the medial voxels or their band on the report's
/// grid, thinned by clearance, nothing else: no robot-aware weight, mixture, refinement, aligned
/// or swept candidates, or bridge tests. Where it differs from the tuned defaults.
VoxelSamplerConfig reportSampler(VoxelSamplerMode mode) {
  VoxelSamplerConfig c;
  c.mode = mode;
  c.cells_longest_axis = 128;
  c.relaxation = 2;
  c.band_width_voxels = 3.0;
  c.clearance_alpha = 1.0;
  c.robot_aware = false;
  c.uniform_fraction = 0.0;
  c.gaussian_fraction = 0.0;
  c.late_bridge_fraction.reset();
  c.bridge_near_radii = 0.0;
  c.refine_attempts = 0;
  c.aligned_fraction = 0.0;
  c.passage_fraction = 0.0;
  return c;
}

using Kind = VoxelSamplerSetting::Kind;
using C = VoxelSamplerConfig;
// late_after up to 2^30 samples, far beyond any run.
constexpr IntRange kLateAfterRange{1, 1 << 30};
constexpr IntRange kRefineRange{0, 1000};

// The table: every key, once.
const VoxelSamplerSetting kSettings[] = {
    {"resolution", &C::cells_longest_axis, Kind::kWhole,
     "grid cells along the bounds' longest axis", kResolutionRange},
    {"relaxation", &C::relaxation, Kind::kWhole, "medial relaxation factor k", kRelaxationRange},
    {"band", &C::band_width_voxels, Kind::kNonNegative,
     "band modes: largest distance from the medial axis, in voxels"},
    {"alpha", &C::clearance_alpha, Kind::kNonNegative, "thinning exponent of the clearance weight"},
    {"uniform", &C::uniform_fraction, Kind::kShare,
     "share of uniform poses; alone, it shrinks the Gaussian share to fit"},
    {"gaussian", &C::gaussian_fraction, Kind::kShare,
     "share of Gaussian pairs (Boor et al. 1999), at most 1 - uniform"},
    {"refine", &C::refine_attempts, Kind::kWhole, "perturbations tried on a colliding candidate",
     kRefineRange},
    {"dither", &C::dither_sigma_voxels, Kind::kNonNegative,
     "a candidate's offset in its voxel: 0 uniform, else a Gaussian sigma in voxels"},
    {"aligned", &C::aligned_fraction, Kind::kShare,
     "share of voxel candidates turned the passage's way"},
    {"bridge", &C::bridge_fraction, Kind::kShare,
     "share of bridge tests (Hsu et al. 2003), at most 1 - uniform - gaussian"},
    {"late_bridge", &C::late_bridge_fraction, Kind::kShare,
     "bridge share from 2 late_after samples on; unset when uniform, gaussian or bridge is given "
     "without it"},
    {"late_after", &C::late_after, Kind::kWhole,
     "samples drawn before the bridge share moves towards late_bridge", kLateAfterRange},
    {"bridge_sigma", &C::bridge_sigma_radii, Kind::kNonNegative,
     "a bridge test's step in robot radii (0: OMPL's)"},
    {"bridge_near", &C::bridge_near_radii, Kind::kNonNegative,
     "a bridge test's first pose within this many robot radii of walls (0: anywhere)"},
    {"passage", &C::passage_fraction, Kind::kShare,
     "share of voxel candidates swept through narrow passages"},
    {"robot_aware", &C::robot_aware, Kind::kFlag, "no candidates where every rotation collides"},
    {"border", &C::border_as_obstacle, Kind::kFlag, "the grid's faces count as walls"},
    {"triangles", &C::triangle_verdicts, Kind::kFlag,
     "the certifier settles poses near walls by triangle tests"},
};

// A little slack for shares that sum to 1 in decimal but not in binary (0.3 + 0.3 + 0.4).
constexpr double kShareSlack = 1e-12;

const VoxelSamplerSetting& settingOf(const VoxelSamplerSetting::Field& field) {
  for (const VoxelSamplerSetting& s : kSettings)
    if (s.field == field) return s;
  VOXPRM_DEMAND(false, "a voxel sampler field without a setting");
}

}  // namespace

std::span<const VoxelSamplerSetting> voxelSamplerSettings() { return kSettings; }

std::string VoxelSamplerSetting::name() const {
  return "voxel sampler setting '" + std::string(key) + "'";
}

std::string VoxelSamplerSetting::values() const {
  switch (kind) {
    case Kind::kWhole:
      return std::to_string(range.lo) + ".." + std::to_string(range.hi);
    case Kind::kNonNegative:
      return "number >= 0";
    case Kind::kShare:
      return "share in [0, 1]";
    case Kind::kFlag:
      return "0 or 1";
  }
  return {};
}

void VoxelSamplerSetting::check(double v) const {
  switch (kind) {
    case Kind::kWhole:
      requireWholeInRange(name(), v, range);
      return;
    case Kind::kNonNegative:
      requireNonNegative(name(), v);
      return;
    case Kind::kShare:
      requireInInterval(name(), v, 0.0, 1.0);
      return;
    case Kind::kFlag:
      return;
  }
}

void VoxelSamplerSetting::set(VoxelSamplerConfig& config, double v) const {
  std::visit(
      [&](auto member) {
        using T = std::remove_reference_t<decltype(config.*member)>;
        if constexpr (std::is_same_v<T, bool>)
          config.*member = v != 0;
        else if constexpr (std::is_same_v<T, std::optional<double>>)
          config.*member = v;
        else
          config.*member = static_cast<T>(v);
      },
      field);
}

std::optional<double> VoxelSamplerSetting::get(const VoxelSamplerConfig& config) const {
  return std::visit(
      [&](auto member) -> std::optional<double> {
        const auto& value = config.*member;
        if constexpr (std::is_same_v<std::remove_cvref_t<decltype(value)>, std::optional<double>>)
          return value;
        else
          return static_cast<double>(value);
      },
      field);
}

VoxelSamplerConfig VoxelSamplerConfig::forMode(VoxelSamplerMode mode) {
  return mode == VoxelSamplerMode::kVoxel ? VoxelSamplerConfig{} : reportSampler(mode);
}

void VoxelSamplerConfig::validate() const {
  for (const VoxelSamplerSetting& s : kSettings)
    if (const std::optional<double> v = s.get(*this)) s.check(*v);
  // The mixture's shares together.
  requireInInterval(settingOf(&C::gaussian_fraction).name(), gaussian_fraction, 0.0,
                    1.0 - uniform_fraction + kShareSlack);
  requireInInterval(settingOf(&C::bridge_fraction).name(), bridge_fraction, 0.0,
                    1.0 - uniform_fraction - gaussian_fraction + kShareSlack);
  // What no setting sets.
  requireNonNegative("voxel sampler aligned_jitter_rad", aligned_jitter_rad);
  requireAtLeast("voxel sampler attempts", attempts, 1);
  VoxelConfig::validate();
}

double VoxelGuide::weight(double d) const {
  const double h = map_->voxelSize();
  const double e = 0.5 * std::sqrt(3.0) * h;
  if (config_.robot_aware && radii_.inscribed > 0 && d < radii_.inscribed - e) return 0.0;
  const double d_ref = std::max(h, config_.robot_aware ? radii_.inscribed : 0.0);
  return std::pow(d_ref / std::max(d, d_ref), config_.clearance_alpha);
}

std::shared_ptr<const VoxelGuide> VoxelGuide::build(const TriangleMesh& world,
                                                    const TriangleMesh& robot, const Aabb& bounds,
                                                    const VoxelSamplerConfig& config,
                                                    std::shared_ptr<const VoxelMap> prebuilt) {
  config.validate();
  Stopwatch watch;
  // The band modes select by the medial distance.
  VoxelConfig vc = config;
  vc.medial_distance = vc.medial_distance || config.mode != VoxelSamplerMode::kMedial;
  if (prebuilt != nullptr) {
    auto refuse = [](const std::string& what) {
      throw InputError("prebuilt voxel map does not fit the sampler settings (" + what + ")");
    };
    const GridGeometry expected = voxelGridFor(bounds, vc);
    if (!(prebuilt->grid() == expected))
      refuse("grid " + prebuilt->grid().dimsString() + " != " + expected.dimsString());
    if (prebuilt->relaxation() != vc.relaxation)
      refuse("relaxation " + std::to_string(prebuilt->relaxation()) +
             " != " + std::to_string(vc.relaxation));
    if (vc.medial_distance && prebuilt->medialDistance().empty()) refuse("no medial distance");
  }
  std::shared_ptr<const VoxelMap> dense =
      prebuilt ? std::move(prebuilt)
               : std::make_shared<const VoxelMap>(buildVoxelMap(world, bounds, vc));
  auto guide = prepare(dense, robot, bounds, config);
  guide->dense_ = std::move(dense);
  guide->build_s_ = watch.seconds();
  return guide;
}

std::shared_ptr<const VoxelGuide> VoxelGuide::fromField(std::shared_ptr<const VoxelField> field,
                                                        const TriangleMesh& robot,
                                                        const Aabb& bounds,
                                                        const VoxelSamplerConfig& config) {
  config.validate();
  VOXPRM_DEMAND(field != nullptr, "a voxel guide needs a voxel map");
  if (config.mode != VoxelSamplerMode::kMedial && !field->hasMedialDistance())
    throw InputError("voxel map without a medial distance field for sampler mode '" +
                     voxelModeName(config.mode) + "'");
  const Stopwatch watch;
  auto guide = prepare(std::move(field), robot, bounds, config);
  guide->build_s_ = watch.seconds();
  return guide;
}

std::shared_ptr<VoxelGuide> VoxelGuide::prepare(std::shared_ptr<const VoxelField> field,
                                                const TriangleMesh& robot, const Aabb& bounds,
                                                const VoxelSamplerConfig& config) {
  auto guide = std::shared_ptr<VoxelGuide>(new VoxelGuide());
  guide->config_ = config;
  guide->gaussian_stddev_ = kGaussianStdDevFraction * Se3Space(bounds).maxExtent();
  guide->map_ = std::move(field);
  guide->radii_ = robotRadii(robot);
  guide->axes_ = principalAxes(robot);

  const VoxelField& map = *guide->map_;
  VoxelQuery q;
  q.free_only = true;
  if (config.mode == VoxelSamplerMode::kMedial)
    q.medial_only = true;
  else
    q.max_medial_distance_m = config.band_width_voxels * map.voxelSize();
  // The selection, the candidates and their prefix sums: 24 bytes a free voxel at most.
  const std::uint64_t list_bytes =
      map.freeVoxelCount() * (2 * sizeof(std::size_t) + sizeof(double));
  const std::string list_detail = "up to " + std::to_string(map.freeVoxelCount()) + " free voxels";
  requireMemory(list_bytes, config.memory_limit_bytes, "voxel candidate lists", list_detail);
  std::vector<std::size_t> selected;
  try {
    selected = map.select(q);
    guide->candidates_.reserve(selected.size());
    guide->prefix_.reserve(selected.size());
  } catch (const std::bad_alloc&) {
    rethrowAllocationFailure(list_bytes, "voxel candidate lists", list_detail);
  }
  double total = 0;
  for (std::size_t id : selected) {
    const double w = guide->weight(map.voxelDistance(id));
    if (w <= 0) continue;
    total += w;
    guide->candidates_.push_back(id);
    guide->prefix_.push_back(total);
  }
  if (config.passage_fraction > 0) {
    // Narrow enough that the robot fits only turned the passage's way: below its middle
    // half-extent (a rod's radius, a plate's half width) plus the voxel error.
    const double narrow = 0.5 * guide->axes_.extents[1] + map.voxelSize();
    for (std::size_t id : guide->candidates_)
      if (map.medial(id) && map.voxelDistance(id) < narrow) guide->passage_.push_back(id);
  }
  guide->bridge_stddev_ = config.bridge_sigma_radii > 0
                              ? config.bridge_sigma_radii * guide->radii_.circumscribed
                              : guide->gaussian_stddev_;
  // Only when a bridge or late bridge share is set: the list can be large (8 bytes a near
  // voxel). The OMPL adapter and the density command, which draw at a run's start, build it
  // without using it; on Easy that costs nothing measurable (docs/benchmarks.md, "Near bridge
  // tests").
  const bool bridges = config.bridge_fraction > 0 || config.late_bridge_fraction.value_or(0.0) > 0;
  if (config.bridge_near_radii > 0 && bridges) {
    VoxelQuery nq;
    requireMemory(map.freeVoxelCount() * sizeof(std::size_t), config.memory_limit_bytes,
                  "bridge near voxel list",
                  "up to " + std::to_string(map.freeVoxelCount()) + " free voxels");
    nq.max_clearance_m = config.bridge_near_radii * guide->radii_.circumscribed +
                         0.5 * std::sqrt(3.0) * map.voxelSize();
    guide->near_ = map.select(nq);
  }
  return guide;
}

Pose VoxelGuide::bridgeStart(const Aabb& bounds, Rng& rng) const {
  Pose a;  // position drawn first, as bridgeTest
  a.p = near_.empty() ? rng.inBox(bounds)
                      : dither(map_->grid().centre(near_[rng.below(near_.size())]), rng)
                            .cwiseMax(bounds.min)
                            .cwiseMin(bounds.max);
  a.q = rng.rotation();
  return a;
}

std::size_t VoxelGuide::pickVoxel(Rng& rng) const {
  VOXPRM_DEMAND(!candidates_.empty(), "pickVoxel without candidates");
  const double u = rng.uniform01() * prefix_.back();
  const auto it = std::upper_bound(prefix_.begin(), prefix_.end(), u);
  const auto i =
      std::min<std::size_t>(static_cast<std::size_t>(it - prefix_.begin()), candidates_.size() - 1);
  return candidates_[i];
}

VoxelSampler::VoxelSampler(const CollisionChecker& checker, std::shared_ptr<const VoxelGuide> guide,
                           std::string name)
    : checker_(checker), guide_(std::move(guide)), name_(std::move(name)) {
  VOXPRM_DEMAND(guide_ != nullptr, "voxel sampler needs a guide");
  bridge_ = guide_->bridgeShare(0);
}

Pose VoxelGuide::candidate(Rng& rng, const Aabb& bounds, bool* aligned_out) const {
  const std::size_t id = pickVoxel(rng);
  Vec3 p = dither(map_->grid().centre(id), rng);
  Pose x;
  // The extra draw only when aligned rotations are on, so that aligned_fraction 0 keeps the
  // stream (and every result) of the sampler without them.
  const bool aligned = config_.aligned_fraction > 0 && rng.uniform01() < config_.aligned_fraction;
  x.q = aligned ? alignedRotation(id, rng) : rng.rotation();
  // An aligned robot is centred on the passage by its centroid, not by its reference point
  // (they differ for a mesh whose origin is off its centre).
  if (aligned) p -= x.q * axes_.centroid;
  x.p = p.cwiseMax(bounds.min).cwiseMin(bounds.max);
  if (aligned_out != nullptr) *aligned_out = aligned;
  return x;
}

Vec3 VoxelGuide::dither(const Vec3& c, Rng& rng) const {
  const double h = map_->voxelSize();
  const double sigma = config_.dither_sigma_voxels;
  Vec3 p;
  for (int i = 0; i < 3; ++i)
    p[i] = sigma > 0 ? c[i] + sigma * h * rng.normal() : c[i] + h * (rng.uniform01() - 0.5);
  return p;
}

Pose VoxelGuide::passageCandidate(Rng& rng, const Aabb& bounds) const {
  VOXPRM_DEMAND(!passage_.empty(), "passageCandidate without passage voxels");
  const std::size_t id = passage_[rng.below(passage_.size())];
  Pose x;
  x.q = alignedRotation(id, rng);
  const Vec3 along = x.q * axes_.axes.col(2);
  const double t = 2.0 * rng.uniform01() - 1.0;
  // Dithered as candidate() is: the passage's true centre line can lie anywhere in the voxel.
  const Vec3 p =
      dither(map_->grid().centre(id), rng) + t * axes_.extents[2] * along - x.q * axes_.centroid;
  x.p = p.cwiseMax(bounds.min).cwiseMin(bounds.max);
  return x;
}

Quat VoxelGuide::alignedRotation(std::size_t id, Rng& rng) const {
  const double h = map_->voxelSize();
  const double d = map_->voxelDistance(id);
  const int spacing = std::isfinite(d) ? std::clamp(static_cast<int>(std::lround(d / h)), 1, 4) : 4;
  const PassageFrame f = map_->passageFrame(id, spacing);
  if (!f.valid || !(f.strength[0] > 0)) return rng.rotation();
  // Robot axes (thinnest, middle, longest) onto the passage's (strongest .. weakest), with one
  // of the four sign choices that keep it a rotation.
  Eigen::Matrix3d target = f.axes;
  if (target.determinant() < 0) target.col(1) = -target.col(1);
  const auto flip = static_cast<int>(rng.below(4));
  if (flip & 1) {
    target.col(0) = -target.col(0);
    target.col(1) = -target.col(1);
  }
  if (flip & 2) {
    target.col(1) = -target.col(1);
    target.col(2) = -target.col(2);
  }
  Quat q(target * axes_.axes.transpose());
  // In a tube the two strong directions are alike: any roll about the tube's axis.
  const bool tube = f.strength[0] - f.strength[1] < f.strength[1] - f.strength[2];
  if (tube)
    q = Quat(Eigen::AngleAxisd(2.0 * std::numbers::pi * rng.uniform01(), target.col(2))) * q;
  // The tilt's scale is itself random, u^2 of the maximum (half of the draws below a quarter
  // of it): a tight passage admits only a few degrees, a wide one wants variety.
  const double u = rng.uniform01();
  const double s = config_.aligned_jitter_rad * u * u;
  if (s > 0) q = randomTilt(rng, s) * q;
  return q.normalized();
}

Pose VoxelGuide::perturb(const Pose& x, Rng& rng, const Aabb& bounds, double scale) const {
  const double h = scale * map_->voxelSize();
  Pose y;
  for (int k = 0; k < 3; ++k)
    y.p[k] = std::clamp(x.p[k] + h * rng.normal(), bounds.min[k], bounds.max[k]);
  y.q = (x.q * randomTilt(rng, scale * config_.refine_rotation_rad)).normalized();
  return y;
}

bool VoxelGuide::surelyInContact(const Vec3& p) const {
  if (!config_.robot_aware || radii_.inscribed <= 0) return false;
  const auto id = map_->grid().linearAt(p);
  if (!id) return false;
  // D(p) <= f(c) + h sqrt(3)/2 + |p - c| (see clearance_certifier.h for the lower bound).
  const double upper = map_->voxelDistance(*id) + 0.5 * std::sqrt(3.0) * map_->voxelSize() +
                       (p - map_->grid().centre(*id)).norm();
  return upper < radii_.inscribed;
}

bool VoxelSampler::accept(const Pose& x) {
  // settle counts what isValid would; FCL decides the rest.
  const std::optional<bool> settled = settle(x);
  return settled ? *settled : !checker_.inContact(x);
}

std::optional<bool> VoxelSampler::settle(const Pose& x) {
  ++stats_.attempts;
  if (guide_->surelyInContact(x.p)) return false;
  ++stats_.validity_checks;
  return checker_.settle(x);
}

double VoxelGuide::bridgeShare(std::uint64_t samples_drawn) const {
  if (!config_.late_bridge_fraction) return config_.bridge_fraction;
  const double n = static_cast<double>(config_.late_after);
  const double t = std::clamp((static_cast<double>(samples_drawn) - n) / n, 0.0, 1.0);
  return config_.bridge_fraction + (*config_.late_bridge_fraction - config_.bridge_fraction) * t;
}

void VoxelSampler::beginBatch(std::uint64_t samples_drawn) {
  bridge_ = guide_->bridgeShare(samples_drawn);
}

bool VoxelSampler::sample(Rng& rng, Pose& out) {
  ++stats_.calls;
  const bool ok = guide_->drawValid(
      rng, checker_.space().bounds(), guide_->config().attempts, bridge_,
      [this](const Pose& x) { return accept(x); }, [this](const Pose& x) { return settle(x); },
      [this](const Pose& x) { return !checker_.inContact(x); }, out);
  if (ok) ++stats_.successes;
  return ok;
}

}  // namespace voxprm
