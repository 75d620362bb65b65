#pragma once
// Samplers by name, for the CLI and benchmarks. The table lives in sampler_registry.cpp: a new
// sampler adds one entry there (explicit, because static self-registration in a static library
// is dropped by the linker when nothing else references the object file).
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "voxprm/collision/clearance_certifier.h"
#include "voxprm/collision/collision_checker.h"
#include "voxprm/geometry/mesh.h"
#include "voxprm/sampling/state_sampler.h"
#include "voxprm/voxel/voxel_map.h"

namespace voxprm {

/// What a sampler factory may use to prepare itself (a voxel-guided sampler builds its distance
/// field here, once, before the planner starts; that time is the run's preprocessing time).
/// All references must outlive every sampler made from the returned allocator.
struct SamplerContext {
  /// The set-up checker (bounds, robot): preparation reads its space. Samplers check with the
  /// checker they are bound to (PreparedSampler::allocator), not necessarily this one.
  const CollisionChecker& checker;
  const TriangleMesh& robot;  ///< robot frame, reference point at the origin
  const TriangleMesh& world;  ///< world frame
  unsigned threads{1};        ///< threads the factory may use for its preprocessing
  /// World points known to be free (start and goal positions): seeds of the voxel solid fill.
  std::vector<Vec3> free_seeds_world{};
  /// Voxel samplers: grid cells along the longest axis (0 = the mode's default) and the medial
  /// relaxation factor (-1 = the mode's default).
  int resolution{0};
  int relaxation{-1};
  /// Voxel samplers: "key=value" settings from a name such as "voxel:uniform=0.3,band=4", applied
  /// over the mode's defaults and resolution/relaxation above; the keys, their ranges and rules
  /// are voxelSamplerSettings() (voxel_sampler.h), in words voxelSamplerSettingsHelp().
  std::string options{};
  /// Voxel samplers: a voxel map built earlier for this world, bounds and settings (a roadmap
  /// file's), used instead of voxelizing; null builds one. Ignored by the other samplers.
  std::shared_ptr<const VoxelMap> prebuilt_map{};
};

/// Makes a sampler that checks its candidates with `checker` (which must outlive it). Must be
/// callable concurrently.
using SamplerMaker = std::function<std::unique_ptr<StateSampler>(const CollisionChecker& checker)>;

/// A sampler ready for planning: what its preparation produced, and how to make one sampler per
/// planner thread once the planner's checker is known (BoundSampler).
struct PreparedSampler {
  SamplerMaker make;
  /// For the voxel samplers: certifies states and motions collision-free from the distance
  /// field (BoundSampler wraps the set-up checker in a CertifiedChecker with it).
  std::shared_ptr<const ClearanceCertifier> certifier;
  /// Medial voxels of the voxel map (0 for samplers without one).
  std::size_t medial_voxels{0};
  /// Candidate voxels the sampler draws from (0 for samplers without a voxel map).
  std::size_t candidate_voxels{0};
  /// The voxel samplers' map (null for the others), e.g. to save it with a roadmap.
  std::shared_ptr<const VoxelMap> voxel_map{};

  /// Samplers that check with `checker` (which must outlive them).
  [[nodiscard]] StateSamplerAllocator allocator(const CollisionChecker& checker) const;
};

/// A prepared sampler bound to the checker a planner gets: `base` itself, or a CertifiedChecker
/// over `base` when the sampler's preparation made a certifier, and the allocator of samplers
/// that check with it. `base` and `prepared` must outlive the binding; movable.
class BoundSampler {
 public:
  BoundSampler(const PreparedSampler& prepared, const CollisionChecker& base);

  /// The checker to hand the planner (and to read the run's counters from).
  [[nodiscard]] const CollisionChecker& checker() const { return *checker_; }
  /// Samplers that check with checker().
  [[nodiscard]] const StateSamplerAllocator& allocator() const { return allocator_; }

 private:
  std::unique_ptr<const CollisionChecker> certified_;
  const CollisionChecker* checker_;
  StateSamplerAllocator allocator_;
};

/// Prepares shared data (if any) and returns the sampler.
using SamplerFactory = std::function<PreparedSampler(const SamplerContext&)>;

struct SamplerInfo {
  std::string name;
  std::string summary;
  SamplerFactory factory;
};

/// Every known sampler, in a fixed order.
[[nodiscard]] const std::vector<SamplerInfo>& samplerRegistry();
/// The names, in registry order.
[[nodiscard]] std::vector<std::string> samplerNames();
/// The voxel samplers' settings for --help, one line each ending in '\n':
/// "  <key>  <values>  <what it sets> (default <value>)", the default per mode where the modes
/// differ ("(default voxel 80, medial and medial-band 128)"). From voxelSamplerSettings().
[[nodiscard]] std::string voxelSamplerSettingsHelp();
/// Runs the named factory. A voxel sampler's name may carry settings after a colon
/// ("voxel:uniform=0.3,band=4"; see SamplerContext::options).
/// @throws InputError "unknown sampler '<name>' (valid: uniform, ...)", or naming a bad setting.
[[nodiscard]] PreparedSampler prepareSampler(std::string_view name, const SamplerContext& context);
/// prepareSampler(name, context).allocator(context.checker).
[[nodiscard]] StateSamplerAllocator makeSamplerAllocator(std::string_view name,
                                                         const SamplerContext& context);

}  // namespace voxprm
