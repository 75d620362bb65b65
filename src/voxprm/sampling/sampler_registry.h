#pragma once
// Samplers by name, for the CLI and benchmarks. The table lives in sampler_registry.cpp: a new
// sampler adds one entry there (explicit, because static self-registration in a static library
// is dropped by the linker when nothing else references the object file).
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "voxprm/collision/collision_checker.h"
#include "voxprm/geometry/mesh.h"
#include "voxprm/sampling/state_sampler.h"

namespace voxprm {

/// What a sampler factory may use to prepare itself (a voxel-guided sampler builds its distance
/// field here, once, before the planner starts; that time is the run's preprocessing time).
/// All references must outlive every sampler made from the returned allocator.
struct SamplerContext {
  const CollisionChecker& checker;
  const TriangleMesh& robot;  ///< robot frame, reference point at the origin
  const TriangleMesh& world;  ///< world frame
  unsigned threads{1};        ///< threads the factory may use for its preprocessing
};

/// Prepares shared data (if any) and returns the per-thread allocator.
using SamplerFactory = std::function<StateSamplerAllocator(const SamplerContext&)>;

struct SamplerInfo {
  std::string name;
  std::string summary;
  SamplerFactory factory;
};

/// Every known sampler, in a fixed order.
[[nodiscard]] const std::vector<SamplerInfo>& samplerRegistry();
/// The names, in registry order.
[[nodiscard]] std::vector<std::string> samplerNames();
/// Runs the named factory. @throws InputError "unknown sampler '<name>' (valid: uniform, ...)"
[[nodiscard]] StateSamplerAllocator makeSamplerAllocator(std::string_view name,
                                                         const SamplerContext& context);

}  // namespace voxprm
