#include "voxprm/sampling/sampler_registry.h"

#include "voxprm/core/error.h"
#include "voxprm/sampling/uniform_sampler.h"

namespace voxprm {

const std::vector<SamplerInfo>& samplerRegistry() {
  static const std::vector<SamplerInfo> registry = {
      {"uniform", "uniform position in the bounds and uniform rotation (OMPL's uniform sampler)",
       [](const SamplerContext& ctx) -> StateSamplerAllocator {
         const CollisionChecker* checker = &ctx.checker;
         return [checker] { return std::make_unique<UniformSampler>(*checker); };
       }},
  };
  return registry;
}

std::vector<std::string> samplerNames() {
  std::vector<std::string> names;
  for (const auto& s : samplerRegistry()) names.push_back(s.name);
  return names;
}

StateSamplerAllocator makeSamplerAllocator(std::string_view name, const SamplerContext& context) {
  for (const auto& s : samplerRegistry())
    if (s.name == name) return s.factory(context);
  std::string valid;
  for (const auto& n : samplerNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError("unknown sampler '" + std::string(name) + "' (valid: " + valid + ")");
}

}  // namespace voxprm
