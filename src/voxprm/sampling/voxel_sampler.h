#pragma once
// The voxel-guided sampler: the course report's "configuration generation" (cgen) and the fixes
// its conclusion asks for.
//
// Preprocessing (once per problem, VoxelGuide::build): voxelize the world over the space's
// bounds, exact Euclidean distance field, medial voxels with relaxation k, and (band modes) the
// distance from the medial voxels. Candidate voxels get a weight from their clearance d:
//   weight(d) = 0                          when d < r - e   (robot-aware: every orientation
//   collides)
//             = (d_ref / max(d, d_ref))^alpha  otherwise     (the report's thinning: narrow places
//                                                             keep their samples, open space few)
// with r the robot's inscribed radius about its reference point, e = h sqrt(3)/2 the voxel
// error, d_ref = max(h, r). Picking a voxel by weight (binary search over the prefix sums,
// O(log n)) is the report's "drop with a probability that grows with clearance" without the
// wasted draws.
//
// A sample: with probability uniform_fraction a plain uniform pose, with probability
// gaussian_fraction a Gaussian pair (Boor et al. 1999: a uniform pose and a neighbour at OMPL's
// standard deviation, kept when exactly one is valid) (the mixture), else a
// weighted voxel, its centre dithered uniformly within the voxel (or by a Gaussian of sigma
// dither_sigma_voxels voxels), and a uniformly random rotation. When the candidate collides, up
// to refine_attempts small perturbations of position (Gaussian, one voxel) and rotation
// (Gaussian, refine_rotation_rad) are tried before it is dropped (the report's "local C-space"
// idea). Modes:
//   medial       - candidates are the medial voxels (the report's sampler, with dither)
//   medial-band  - candidates are the voxels within band_width of the medial axis (the "fuzzy
//                  band", so the entry and exit of a passage are covered)
// A share aligned_fraction of voxel candidates gets a passage-aligned rotation instead of a
// uniform one (alignedRotation): the position is what the voxel map knows, and in a narrow
// passage it also knows which way the passage runs. A share passage_fraction of voxel
// candidates is swept instead (passageCandidate): a narrow medial voxel picked uniformly, an
// aligned rotation, the robot moved along its longest axis by up to its length, so that the
// entry and exit of a passage are sampled too.
// A share of the draws can be bridge tests (Hsu et al. 2003): bridge_fraction, moving to
// late_bridge_fraction as the run's sample count (StateSampler::beginBatch) goes from late_after
// to 2 late_after, the other kinds keeping their ratios in the rest. With bridge_near_radii,
// a bridge test's first pose is at a free voxel near the walls: a uniform pose is often free,
// with the robot clear of the world, and a bridge needs it in collision. The three poses go to
// the certifier before any goes to FCL (lazyBridgeFrom): the same acceptance rule with fewer
// FCL calls, though other draws (the second pose is drawn even when the first is free;
// docs/benchmarks.md, "Lazy bridge tests"). Each attempt of a sample call picks its kind; once
// a bridge test is picked, the call's remaining attempts are all bridge tests, so at least that
// share of the calls are.
//   voxel        - the tuned default: band + robot-aware weighting + mixture + refinement +
//                  aligned rotations + swept passage candidates + late bridge tests near the
//                  walls (the values: VoxelSamplerConfig's defaults, each with the measurement
//                  in docs/benchmarks.md that chose it)
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "voxprm/collision/clearance_certifier.h"
#include "voxprm/core/checks.h"
#include "voxprm/geometry/robot_radii.h"
#include "voxprm/sampling/baseline_samplers.h"
#include "voxprm/sampling/state_sampler.h"
#include "voxprm/voxel/voxel_map.h"

namespace voxprm {

enum class VoxelSamplerMode { kMedial, kMedialBand, kVoxel };

/// The voxel samplers' settings. The defaults are the tuned `voxel` sampler's; forMode gives the
/// report's (medial, medial-band). The voxel map's settings are the VoxelConfig it extends, as
/// buildVoxelMap takes them (VoxelGuide::build builds the band modes' medial distance whatever
/// medial_distance says); threads and memory_limit_bytes also serve the candidate lists and the
/// certifier's preparation. The "key=value" settings a sampler name carries are
/// voxelSamplerSettings().
struct VoxelSamplerConfig : VoxelConfig {
  /// The tuned sampler's map: 80 cells along the longest axis, not 128 (docs/benchmarks.md
  /// "Grid resolution of the voxel sampler", 10 seeds: Easy 0.158 -> 0.058 s, Twistycool 0.41 ->
  /// 0.27 s, cubicles 0.23 -> 0.29 s; preprocessing 3-4x cheaper), relaxation 4 (from the
  /// sweep that chose the band and the mixture, below), one preparation thread.
  VoxelSamplerConfig() : VoxelConfig{.cells_longest_axis = 80, .relaxation = 4, .threads = 1} {}

  VoxelSamplerMode mode{VoxelSamplerMode::kVoxel};
  // The band, thinning, mixture and refinements: chosen from the sweep recorded in
  // docs/benchmarks.md ("Choosing the voxel sampler's defaults"): the best geometric mean of
  // time to solve over Easy, cubicles and Twistycool; then half of the uniform share given to
  // Gaussian pairs (the head-to-head: faster on Twistycool and Apartment, alike elsewhere).
  double band_width_voxels{8.0};   ///< band modes: max distance from the medial axis, in voxels
  double clearance_alpha{0.5};     ///< thinning exponent of weight(d)
  bool robot_aware{true};          ///< weight 0 where every orientation collides
  double uniform_fraction{0.25};   ///< mixture: share of plain uniform candidates
  double gaussian_fraction{0.25};  ///< mixture: share of Gaussian pairs (uniform + this <= 1)
  /// mixture: share of bridge tests (Hsu et al. 2003: two invalid poses a Gaussian step apart,
  /// their midpoint kept when valid); uniform + gaussian + this <= 1
  double bridge_fraction{0.0};
  /// The bridge share later in a run: it moves linearly from bridge_fraction to this between
  /// late_after and 2 late_after samples drawn (StateSampler::beginBatch), and the other kinds
  /// (uniform, Gaussian, voxel candidates) keep their ratios in the rest; unset,
  /// bridge_fraction throughout. Bridge tests find the narrow passages of rotation puzzles but
  /// cost about a hundred checks per sample, so a run pays for them only once the cheap draws
  /// have failed for a while. In [0, 1]. 0.5 from 3000 samples: docs/benchmarks.md "Late bridge
  /// tests" (alpha-1.5, 10 s: 5/10 solved without, 8/10 and 16/20 with; bugtrap 10/10 and 20/20
  /// as without; Easy, Twistycool and cubicles solve before 3000 samples).
  std::optional<double> late_bridge_fraction{0.5};
  std::uint64_t late_after{3000};
  /// Standard deviation of a bridge test's second pose, in robot circumscribed radii R; 0:
  /// OMPL's (0.1 x the space's maximum extent). As in gaussianPose, it sets the rotation step too
  /// (2 sd / sqrt(3) radians per tangent component), so for a large robot any setting gives a
  /// nearly uniform rotation and only the translation step changes.
  double bridge_sigma_radii{0.0};
  /// When > 0, a bridge test's first pose is at a free voxel whose clearance is at most this many
  /// robot circumscribed radii plus the voxel error e, instead of anywhere in the bounds: at 1,
  /// about where some rotation can collide. The voxel is picked uniformly, the point placed in it
  /// as a voxel candidate's (dither). Without such voxels (or without a bridge share, when the
  /// list is not built) the first pose is uniform in the bounds. With border_as_obstacle the
  /// grid's border counts as a wall here too, though the collision checker has none there.
  /// 1: docs/benchmarks.md "Near bridge tests" (alpha-1.5, 10 s: seeds 1-10 8/10, 3.74 s ->
  /// 10/10, 1.64 s; seeds 101-120 14/20, 8.64 s -> 18/20, 2.12 s; bugtrap seeds 101-120 20/20 ->
  /// 18/20 at the same median, seeds 1-10 10/10, 0.94 -> 2.07 s).
  double bridge_near_radii{1.0};
  double dither_sigma_voxels{0.0};  ///< 0: uniform within the voxel; > 0: Gaussian sigma
  unsigned refine_attempts{4};      ///< perturbations of a colliding candidate
  double refine_rotation_rad{0.3};
  /// Share of voxel candidates whose rotation is passage-aligned instead of uniform (see
  /// VoxelGuide::alignedRotation). A quarter: docs/benchmarks.md "Passage-aligned rotations"
  /// (0.5 then: Apartment 2/3 -> 5/5 solved, Easy 2.4x faster) and "Robot sphere trees" (0.25
  /// once checks got cheaper: Twistycool 0.50 -> 0.18 s, Easy, cubicles, Apartment and alpha-1.5
  /// alike, bugtrap 0.60 -> 0.81 s).
  double aligned_fraction{0.25};
  /// Largest Gaussian tilt (per component) of an aligned rotation; each draw scales it by u^2.
  double aligned_jitter_rad{0.2};
  /// Share of voxel candidates drawn from the passage voxels instead (see
  /// VoxelGuide::passageCandidate): medial voxels narrower than the robot's middle half-extent
  /// plus a voxel, each picked with the same probability (the clearance weights would give a
  /// thin gap with many voxels nearly all the draws). Half: docs/benchmarks.md "Swept passage
  /// candidates" (10 seeds: bugtrap 0/10 -> 10/10 in 10 s, median 0.77-1.0 s; alpha-1.5 3/10;
  /// Easy, cubicles, Apartment alike or faster; Twistycool 0.35 -> 0.43-0.50 s).
  double passage_fraction{0.5};
  /// The tuned sampler's certifier also settles poses near walls by triangle tests
  /// (ClearanceCertifier::decide) instead of FCL calls.
  bool triangle_verdicts{true};
  unsigned attempts{kDefaultSampleAttempts};

  /// The defaults of each mode: the tuned sampler's above, or the report's (medial voxels or
  /// their band, thinned by clearance, nothing else; reportSampler in voxel_sampler.cpp).
  [[nodiscard]] static VoxelSamplerConfig forMode(VoxelSamplerMode mode);
  /// Checks every setting of voxelSamplerSettings() by its range, the mixture's shares together,
  /// the rest, and the voxel map's settings (VoxelConfig::validate).
  /// @throws InputError in the shared form (core/checks.h) naming the setting: "voxel sampler
  ///         setting 'band': must be a finite number >= 0, got -1".
  void validate() const;
};

/// One "key=value" setting of the voxel samplers (a sampler name's "voxel:band=4"): its key, the
/// field it sets, the values it takes and a line of help. The one list of keys: parsing, the
/// unknown-key message, the range checks and --help all walk voxelSamplerSettings().
struct VoxelSamplerSetting {
  enum class Kind {
    kWhole,        ///< a whole number in `range`
    kNonNegative,  ///< a finite number >= 0
    kShare,        ///< a share in [0, 1]
    kFlag,         ///< 0 for off, any other number for on
  };
  using Field =
      std::variant<int VoxelSamplerConfig::*, unsigned VoxelSamplerConfig::*,
                   std::uint64_t VoxelSamplerConfig::*, double VoxelSamplerConfig::*,
                   std::optional<double> VoxelSamplerConfig::*, bool VoxelSamplerConfig::*>;

  std::string_view key;
  Field field;
  Kind kind;
  std::string_view help;
  IntRange range{0, 0};  ///< kWhole only

  /// "voxel sampler setting '<key>'": what its messages call it.
  [[nodiscard]] std::string name() const;
  /// The values it takes, in words: "2..2048", "number >= 0", "share in [0, 1]", "0 or 1".
  [[nodiscard]] std::string values() const;
  /// @throws InputError in the shared form (core/checks.h) unless `v` is one of its values.
  void check(double v) const;
  /// Sets the field. @pre check(v) passed
  void set(VoxelSamplerConfig& config, double v) const;
  /// The field's value, nullopt for an unset optional.
  [[nodiscard]] std::optional<double> get(const VoxelSamplerConfig& config) const;
};

/// Every voxel sampler setting, in the order messages and --help list them.
[[nodiscard]] std::span<const VoxelSamplerSetting> voxelSamplerSettings();

/// The shared, read-only preprocessing of a problem for the voxel samplers.
class VoxelGuide {
 public:
  /// Builds the voxel map over the checker's bounds and the candidate voxels.
  /// @throws InputError for an invalid config or a grid over the memory limit.
  /// @param bounds the position bounds of the state space (the grid covers them)
  /// @param prebuilt a map built earlier for this world, bounds and config (a roadmap file's),
  ///        used instead of voxelizing; null builds one. @throws InputError "prebuilt voxel map
  ///        does not fit the sampler settings (<what>)" when its grid, relaxation or medial
  ///        distance field is not what `config` would build.
  static std::shared_ptr<const VoxelGuide> build(const TriangleMesh& world,
                                                 const TriangleMesh& robot, const Aabb& bounds,
                                                 const VoxelSamplerConfig& config,
                                                 std::shared_ptr<const VoxelMap> prebuilt = {});

  /// The guide over a voxel map that something else keeps (a rolling window, a sparse map):
  /// the candidates and lists as build() makes them from its own map.
  /// @throws InputError for an invalid config, a map without the medial distance a band mode
  ///         needs, or candidate lists over the memory limit.
  static std::shared_ptr<const VoxelGuide> fromField(std::shared_ptr<const VoxelField> field,
                                                     const TriangleMesh& robot, const Aabb& bounds,
                                                     const VoxelSamplerConfig& config);

  [[nodiscard]] const VoxelField& map() const { return *map_; }
  [[nodiscard]] std::shared_ptr<const VoxelField> sharedMap() const { return map_; }
  /// The dense map build() made or was given (null for a guide fromField), e.g. to save it.
  [[nodiscard]] std::shared_ptr<const VoxelMap> denseMap() const { return dense_; }
  [[nodiscard]] const RobotRadii& radii() const { return radii_; }
  [[nodiscard]] const VoxelSamplerConfig& config() const { return config_; }
  /// Candidate voxels (linear indices, ascending) and the prefix sums of their weights.
  [[nodiscard]] const std::vector<std::size_t>& candidates() const { return candidates_; }
  [[nodiscard]] std::size_t medialVoxels() const { return map_->medialVoxelCount(); }
  /// Seconds spent building (voxel map + candidates).
  [[nodiscard]] double buildSeconds() const { return build_s_; }
  /// A candidate voxel drawn by weight. @pre !candidates().empty()
  [[nodiscard]] std::size_t pickVoxel(Rng& rng) const;
  /// Clearance weight of a voxel (see the file comment).
  [[nodiscard]] double weight(double clearance_m) const;
  /// One candidate pose, valid or not: a weighted voxel, dithered, clamped to `bounds`, with a
  /// uniformly random rotation, or (share aligned_fraction) a passage-aligned one.
  /// @pre !candidates().empty()
  /// @param aligned_out when given, set to whether the rotation is passage-aligned
  [[nodiscard]] Pose candidate(Rng& rng, const Aabb& bounds, bool* aligned_out = nullptr) const;
  /// A rotation that fits the robot to the free space about voxel `id`, from the distance
  /// field's structure tensor (VoxelMap::passageFrame, stencil spacing the voxel's clearance in
  /// voxels, 1..4): the robot's principal axes, thinnest to longest, onto the passage's
  /// directions, strongest (across a slot) to weakest (along a passage), one of the four sign
  /// choices at random; where the passage is tube-like (strength0 - strength1 < strength1 -
  /// strength2) a uniform roll about its axis; then a Gaussian tilt of aligned_jitter_rad u^2
  /// (u uniform in [0, 1)). Uniform where the frame is undefined.
  [[nodiscard]] Quat alignedRotation(std::size_t id, Rng& rng) const;
  /// Passage voxels (linear indices, ascending): the candidates on the medial axis whose
  /// clearance is below the robot's middle half-extent plus one voxel, where the robot fits only
  /// turned the passage's way.
  [[nodiscard]] const std::vector<std::size_t>& passageVoxels() const { return passage_; }
  /// A swept candidate: a passage voxel picked uniformly, an aligned rotation there, and the
  /// robot's centroid moved from the voxel centre along the robot's longest axis by t times its
  /// length, t uniform in [-1, 1]: the robot part-way into or out of the passage, so that
  /// the entry and the exit of a passage get samples turned the right way (the report's
  /// under-sampled ends). @pre !passageVoxels().empty()
  [[nodiscard]] Pose passageCandidate(Rng& rng, const Aabb& bounds) const;
  [[nodiscard]] const PrincipalAxes& robotAxes() const { return axes_; }
  /// A point about voxel centre c: uniform within the voxel, or Gaussian of sigma
  /// dither_sigma_voxels voxels when that is > 0.
  [[nodiscard]] Vec3 dither(const Vec3& c, Rng& rng) const;
  /// A perturbation of x for local refinement: position N(0, scale h) per axis (clamped to
  /// bounds), rotation by a random tangent vector N(0, scale refine_rotation_rad) per component.
  [[nodiscard]] Pose perturb(const Pose& x, Rng& rng, const Aabb& bounds, double scale = 1.0) const;
  /// Robot-aware rejection without FCL: true when the robot's inscribed ball about the
  /// reference point surely reaches the world's surface (only with robot_aware; a sampler's
  /// choice, never a validity verdict).
  [[nodiscard]] bool surelyInContact(const Vec3& p_world) const;
  /// The bridge share after `samples_drawn` samples of a run: bridge_fraction up to late_after,
  /// then linear to late_bridge_fraction at 2 late_after, then constant.
  [[nodiscard]] double bridgeShare(std::uint64_t samples_drawn) const;

  /// The voxel samplers' draw loop, shared by VoxelSampler and the OMPL adapter: up to
  /// `attempts` times, a uniform pose (share uniform_fraction, or always without candidates), a
  /// Gaussian pair (share gaussian_fraction; the valid one when exactly one is valid; both
  /// shares, and the candidates', scaled to the room `bridge` leaves when it is not
  /// bridge_fraction), a bridge
  /// test (share `bridge`, see bridgeShare; the midpoint of two invalid poses when it is valid,
  /// the first pose near the walls with bridge_near_radii, the second bridge_sigma_radii away;
  /// once chosen it keeps the remaining attempts) or a weighted candidate followed by
  /// refine_attempts perturbations, until `valid(pose)` accepts one. Bridge tests run as
  /// lazyBridgeFrom with `settle` and `by_fcl` (valid's answer is settle's when it gives one, else
  /// by_fcl's). @return false when none was accepted (out is then unspecified).
  template <class Valid, class Settle, class ByFcl>
  bool drawValid(Rng& rng, const Aabb& bounds, unsigned attempts, double bridge, Valid&& valid,
                 Settle&& settle, ByFcl&& by_fcl, Pose& out) const {
    const bool have_voxels = !candidates_.empty();
    // The other kinds keep their ratios in the room a changed bridge share leaves.
    const double b0 = config_.bridge_fraction;
    const double scale = bridge == b0 || b0 >= 1 ? 1.0 : (1 - bridge) / (1 - b0);
    const double to_uniform = config_.uniform_fraction * scale;
    const double to_gaussian = to_uniform + config_.gaussian_fraction * scale;
    for (unsigned i = 0; i < attempts; ++i) {
      const double u = have_voxels ? rng.uniform01() : 0.0;
      if (!have_voxels || u < to_uniform) {
        out = Pose{rng.inBox(bounds), rng.rotation()};  // braces: position drawn first
        if (valid(out)) return true;
        continue;
      }
      if (u < to_gaussian) {
        const Pose a{rng.inBox(bounds), rng.rotation()};
        const Pose b = gaussianPose(bounds, a, gaussian_stddev_, rng);
        const bool va = valid(a), vb = valid(b);
        if (va == vb) continue;
        out = va ? a : b;
        return true;
      }
      if (u < to_gaussian + bridge) {
        // A bridge draw keeps the remaining attempts: one test in a hundred succeeds in open
        // worlds, so falling through would make its share of the samples far below `bridge`.
        for (; i < attempts; ++i)
          if (lazyBridgeFrom(bridgeStart(bounds, rng), bounds, bridge_stddev_, rng, settle, by_fcl,
                             out))
            return true;
        return false;
      }
      bool aligned = false;
      Pose x;
      // The pool is empty unless passage_fraction > 0, so the stream without it is unchanged.
      if (!passage_.empty() && rng.uniform01() < config_.passage_fraction) {
        x = passageCandidate(rng, bounds);
        aligned = true;
      } else {
        x = candidate(rng, bounds, &aligned);
      }
      out = x;
      if (valid(out)) return true;
      // An aligned candidate is near a fit already: smaller steps (a quarter).
      const double scale = aligned ? 0.25 : 1.0;
      for (unsigned r = 0; r < config_.refine_attempts; ++r) {
        out = perturb(x, rng, bounds, scale);
        if (valid(out)) return true;
      }
    }
    return false;
  }

 private:
  VoxelGuide() = default;
  /// A bridge test's first pose: at a near voxel (bridge_near_radii), placed by dither, or
  /// without near voxels uniform in `bounds` (as bridgeTest); the rotation uniform.
  [[nodiscard]] Pose bridgeStart(const Aabb& bounds, Rng& rng) const;
  /// Everything but the map: candidates, lists and the robot's radii and axes.
  static std::shared_ptr<VoxelGuide> prepare(std::shared_ptr<const VoxelField> field,
                                             const TriangleMesh& robot, const Aabb& bounds,
                                             const VoxelSamplerConfig& config);
  std::shared_ptr<const VoxelField> map_;
  std::shared_ptr<const VoxelMap> dense_;
  RobotRadii radii_;
  PrincipalAxes axes_;
  VoxelSamplerConfig config_;
  std::vector<std::size_t> candidates_;
  std::vector<double> prefix_;  // prefix_[i] = sum of weights of candidates_[0..i]
  std::vector<std::size_t> passage_;
  double gaussian_stddev_{0};      // OMPL's: 0.1 x the space's maximum extent
  double bridge_stddev_{0};        // bridge_sigma_radii R, or gaussian_stddev_
  std::vector<std::size_t> near_;  // free voxels within bridge_near_radii R + e of the world
  double build_s_{0};
};

/// The voxel-guided valid-state sampler (one per planner thread, sharing a VoxelGuide).
class VoxelSampler final : public StateSampler {
 public:
  VoxelSampler(const CollisionChecker& checker, std::shared_ptr<const VoxelGuide> guide,
               std::string name);
  [[nodiscard]] bool sample(Rng& rng, Pose& out) override;
  [[nodiscard]] std::string_view name() const override { return name_; }
  void beginBatch(std::uint64_t samples_drawn) override;

 private:
  bool accept(const Pose& x);
  /// accept's answer when the sampler's robot-aware test, the bounds or the certifier give it
  /// without FCL (counted as accept counts); nullopt for FCL to tell.
  std::optional<bool> settle(const Pose& x);
  const CollisionChecker& checker_;
  std::shared_ptr<const VoxelGuide> guide_;
  std::string name_;
  double bridge_;  // guide_->bridgeShare of the last beginBatch (of 0 before any)
};

/// Registry names of the voxel modes: "medial", "medial-band", "voxel".
[[nodiscard]] std::string voxelModeName(VoxelSamplerMode mode);

}  // namespace voxprm
