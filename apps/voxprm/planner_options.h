#pragma once
// Planner options several subcommands share.
#include <CLI/CLI.hpp>
#include <string>

#include "voxprm/core/checks.h"
#include "voxprm/planning/planner.h"
#include "voxprm/sampling/sampler_registry.h"

namespace voxprm::cli {

/// The voxel sampler's settings for a subcommand's --help footer, from the settings table.
inline std::string voxelSettingsFooter() {
  return "Voxel sampler settings (--sampler voxel:key=value,key=value; also medial, "
         "medial-band):\n" +
         voxelSamplerSettingsHelp();
}

/// --rotation-weight: PlannerConfig::neighbor_rotation_weight (0, the default, = the robot's).
inline void addRotationWeightOption(CLI::App& sub, double& weight) {
  sub.add_option("--rotation-weight", weight,
                 "weight of the rotation distance in the metric that picks each new vertex's "
                 "nearest neighbours: 0 = the robot's (a rotation counts as far as it moves the "
                 "robot's surface), 1 = OMPL's SE3 metric")
      ->capture_default_str();
}

/// @throws InputError "--rotation-weight: must be a finite number >= 0, got W" (the rule of
///         validNeighborRotationWeight)
inline void requireRotationWeight(double weight) {
  requireNonNegative("--rotation-weight", weight);
}

}  // namespace voxprm::cli
