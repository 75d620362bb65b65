#pragma once
// The one source of randomness. Every random choice in voxprm takes an Rng& passed in
// explicitly; same seed, same stream, on every platform (no std::*_distribution, whose output
// is implementation-defined).
#include <cstdint>
#include <random>

#include "voxprm/core/types.h"

namespace voxprm {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(mix(seed)) {}

  /// Uniform 64-bit integer.
  std::uint64_t next() { return engine_(); }
  /// Uniform double in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform double in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  /// Uniform integer in [0, n). @pre n > 0. Unbiased (Lemire's method with rejection).
  std::uint64_t below(std::uint64_t n);
  /// Standard normal deviate (Marsaglia polar method).
  double normal();
  /// Uniformly random unit quaternion (Shoemake 1992).
  Quat rotation();
  /// Uniform point in a box.
  Vec3 inBox(const Aabb& box);
  /// An independent generator for sub-stream `stream` (threads, per-sample streams):
  /// deterministic in (this generator's seed, stream).
  [[nodiscard]] Rng fork(std::uint64_t stream) const { return Rng(seed_mix_ ^ mix(stream + 1)); }

 private:
  static std::uint64_t mix(std::uint64_t z);  // splitmix64 finalizer
  std::mt19937_64 engine_;
  std::uint64_t seed_mix_{engine_()};
  bool has_spare_{false};
  double spare_{0.0};
};

}  // namespace voxprm
