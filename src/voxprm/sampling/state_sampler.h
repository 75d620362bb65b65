#pragma once
// The valid-state sampler plug point, as OMPL's ValidStateSampler: a planner is handed an
// allocator and asks it for one sampler per thread; each sampler returns valid poses drawn
// with the Rng it is given. A new sampler (issue 4: Gaussian, bridge, obstacle-based, voxel
// guided) plugs in by subclassing StateSampler and adding a line to sampler_registry.cpp; the
// planners do not change.
#include <cstdint>
#include <functional>
#include <memory>
#include <string_view>

#include "voxprm/collision/collision_checker.h"
#include "voxprm/core/rng.h"
#include "voxprm/core/types.h"

namespace voxprm {

/// Per-sampler counters (a sampler is used by one thread, so these are plain integers).
struct SamplerStats {
  std::uint64_t calls{0};            ///< sample() calls
  std::uint64_t successes{0};        ///< calls that returned a valid pose
  std::uint64_t attempts{0};         ///< candidate poses drawn
  std::uint64_t validity_checks{0};  ///< CollisionChecker::isValid/classify/settle calls made

  SamplerStats& operator+=(const SamplerStats& o) {
    calls += o.calls;
    successes += o.successes;
    attempts += o.attempts;
    validity_checks += o.validity_checks;
    return *this;
  }
  SamplerStats& operator-=(const SamplerStats& o) {
    calls -= o.calls;
    successes -= o.successes;
    attempts -= o.attempts;
    validity_checks -= o.validity_checks;
    return *this;
  }
};

/// Draws valid poses (in bounds, collision-free under the checker it was built with).
///
/// Contract, which the planners' determinism relies on: the pose returned by sample() is a
/// function of the Rng stream and of the last beginBatch() value alone (no hidden state carried
/// from one call to the next changes the result), and sample() may be called concurrently on
/// different sampler objects.
class StateSampler {
 public:
  virtual ~StateSampler() = default;
  StateSampler() = default;
  StateSampler(const StateSampler&) = delete;
  StateSampler& operator=(const StateSampler&) = delete;

  /// Draws up to the sampler's attempt budget of candidates from `rng`.
  /// @param rng random stream for this sample
  /// @param out set to a valid pose on success; unspecified on failure
  /// @return false when no valid pose was found within the attempt budget
  [[nodiscard]] virtual bool sample(Rng& rng, Pose& out) = 0;
  /// The registry name ("uniform").
  [[nodiscard]] virtual std::string_view name() const = 0;
  /// Told by a planner, before each batch of samples, how many samples the run has drawn so
  /// far (the same value for every thread's sampler), so that a sampler may change its mixture
  /// as a run goes on without a solution. Callers that never call it get the sampler as at 0.
  virtual void beginBatch(std::uint64_t samples_drawn) { (void)samples_drawn; }

  [[nodiscard]] const SamplerStats& stats() const { return stats_; }
  void resetStats() { stats_ = {}; }

 protected:
  SamplerStats stats_;
};

/// Makes a fresh sampler; called once per planner thread. Must be callable concurrently.
using StateSamplerAllocator = std::function<std::unique_ptr<StateSampler>()>;

/// OMPL's magic::MAX_VALID_SAMPLE_ATTEMPTS: candidates a valid-state sampler draws per call.
inline constexpr unsigned kDefaultSampleAttempts = 100;

}  // namespace voxprm
