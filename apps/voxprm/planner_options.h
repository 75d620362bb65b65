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

// Integer options are read into std::int64_t, whatever the setting's own type, so that a
// negative or huge value reaches the range check as typed: CLI11 reads "-5" into an unsigned
// option as 2^64 - 5. --seed is read as text, since a seed takes all 64 bits unsigned.

/// The help text of a --threads option: what the threads do, and their range.
inline std::string threadsHelp(const std::string& what) {
  return what + " (1.." + std::to_string(maxThreads()) + ": " +
         std::to_string(kThreadsPerHardwareThread) + " x the hardware threads)";
}

/// What --help says of a --time-limit: `what`, then that a limit too large for the clock is none.
inline std::string timeLimitHelp(const std::string& what) {
  return what + "; a limit too large for the clock (such as 1e308 or inf) is no limit";
}

/// --seed, read as text (parseSeed checks it: 0..2^64 - 1).
inline CLI::Option* addSeedOption(CLI::App& sub, std::string& seed, const std::string& help) {
  return sub.add_option("--seed", seed, help + " (0..2^64 - 1)")
      ->capture_default_str()
      ->type_name("UINT");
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

/// The rounds --simplify takes.
inline constexpr IntRange kSimplifyRange{0, 100};

/// --simplify: PlannerConfig::simplify_rounds.
inline void addSimplifyOption(CLI::App& sub, std::int64_t& rounds) {
  sub.add_option("--simplify", rounds,
                 "rounds of path simplification after the shortcut (shortcuts between points on "
                 "the path, partial shortcuts of the position or the rotation, a greedy pass: as "
                 "OMPL's simplifyMax); 0 = the shortcut alone (0..100)")
      ->capture_default_str();
}

}  // namespace voxprm::cli
