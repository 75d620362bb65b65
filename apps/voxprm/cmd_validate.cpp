// voxprm validate: re-checks a path against a problem at a chosen motion resolution and says
// where the first collision is (collision/path_check.h does the work).
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "command.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/collision/path_check.h"
#include "voxprm/core/error.h"
#include "voxprm/problem/problem.h"

namespace voxprm::cli {
namespace {

constexpr int kExitPathInvalid = 1;

struct ValidateOptions {
  std::string cfg;
  std::string path;
  double resolution_scale{1.0};
  bool json{false};
};

const char* reasonName(Validity v) {
  switch (v) {
    case Validity::kValid:
      return "valid";
    case Validity::kOutOfBounds:
      return "out_of_bounds";
    case Validity::kInContact:
      return "in_contact";
  }
  return "?";
}

std::string poseText(const Pose& x) {
  std::ostringstream s;
  s << std::setprecision(10) << x.p.x() << ' ' << x.p.y() << ' ' << x.p.z() << ' ' << x.q.x() << ' '
    << x.q.y() << ' ' << x.q.z() << ' ' << x.q.w();
  return s.str();
}

int runValidate(const ValidateOptions& o) {
  if (!(o.resolution_scale > 0 && o.resolution_scale <= 1e6)) {
    std::ostringstream m;
    m << "--resolution-scale: must be in (0, 1e6], got " << o.resolution_scale;
    throw InputError(m.str());
  }
  const Problem pb = loadProblem(o.cfg);
  const std::vector<Pose> path = readPath(o.path);
  const Se3Space space(pb.bounds);
  const MeshChecker checker(pb.robot, pb.world, space);
  const double scale = o.resolution_scale;

  const PathCheck r = checkPath(checker, path, scale);
  const CheckCounters counts = checker.counters();
  const std::uint64_t state_checks = counts.state_checks, fcl_calls = counts.fcl_calls,
                      motion_checks = counts.motion_checks;
  const std::size_t invalid_states = r.invalid_states, invalid_motions = r.invalid_motions;
  const std::optional<PathFault>& first = r.first;
  const bool valid = r.valid();

  if (o.json) {
    nlohmann::json j;
    j["problem"] = pb.name;
    j["cfg"] = o.cfg;
    j["path"] = o.path;
    j["resolution_scale"] = scale;
    j["translation_segment"] = space.translationSegment() * scale;
    j["rotation_segment"] = space.rotationSegment() * scale;
    j["states"] = path.size();
    j["invalid_states"] = invalid_states;
    j["motions"] = r.motions;
    j["invalid_motions"] = invalid_motions;
    j["motion_checks"] = motion_checks;
    j["state_checks"] = state_checks;
    j["fcl_calls"] = fcl_calls;
    j["start_distance"] = space.distance(path.front(), pb.start);
    j["goal_distance"] = space.distance(path.back(), pb.goal);
    j["valid"] = valid;
    if (first) {
      const Pose& x = first->pose;
      j["first_collision"] = {
          {"segment", first->segment},
          {"t", first->t},
          {"state", first->state ? nlohmann::json(*first->state) : nlohmann::json(nullptr)},
          {"reason", reasonName(first->reason)},
          {"pose", {x.p.x(), x.p.y(), x.p.z(), x.q.x(), x.q.y(), x.q.z(), x.q.w()}}};
    } else {
      j["first_collision"] = nullptr;
    }
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "problem:    " << pb.name << " (" << o.cfg << ")\n"
              << "path:       " << o.path << ": " << path.size() << " states, " << path.size() - 1
              << " motions\n"
              << "resolution: scale " << scale << ": longest valid segment "
              << space.translationSegment() * scale << " (translation), "
              << space.rotationSegment() * scale << " rad (rotation)\n"
              << "states:     " << path.size() << " checked, " << invalid_states << " invalid\n"
              << "motions:    " << r.motions << " checked, " << invalid_motions << " invalid ("
              << state_checks << " state checks, " << fcl_calls << " FCL calls)\n"
              << "ends:       start gap " << space.distance(path.front(), pb.start) << ", goal gap "
              << space.distance(path.back(), pb.goal) << "\n";
    if (first) {
      std::cout << "first collision: segment " << first->segment << " (states " << first->segment
                << " -> " << first->segment + 1 << ") at t = " << first->t;
      if (first->state) std::cout << " (path state " << *first->state << ")";
      std::cout << ": " << describe(first->reason) << " at pose " << poseText(first->pose) << "\n";
    }
    std::cout << (valid ? "valid" : "INVALID") << "\n";
  }
  return valid ? kExitSolved : kExitPathInvalid;
}

const Registrar reg(
    "validate",
    "Re-check a path against a problem (every state, every motion) at a chosen resolution", 30,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<ValidateOptions>();
      sub.add_option("cfg", o->cfg, "OMPL.app problem (.cfg)")->required();
      sub.add_option("path", o->path, "path file: one 'x y z qx qy qz qw' line per state")
          ->required();
      sub.add_option("--resolution-scale", o->resolution_scale,
                     "scale of OMPL's longest valid segment (1 = OMPL's default, 0.1 = 10x finer)")
          ->capture_default_str();
      sub.add_flag("--json", o->json, "print one JSON object");
      sub.footer("Exit status: 0 the path is valid, 1 it is not, 2 bad input.");
      return [o] { return runValidate(*o); };
    });

}  // namespace
}  // namespace voxprm::cli
