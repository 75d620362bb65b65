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
#include "voxprm/planning/stats_fields.h"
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

/// What validate found.
struct ValidateReport {
  std::string problem{};  // the problem's name
  std::string cfg{}, path{};
  double resolution_scale{1.0};
  double translation_segment{0.0}, rotation_segment{0.0};  // at that scale (rotation in rad)
  PathCheck check{};
  CheckCounters checks{};  // the checker's over the check
  double start_distance{0.0}, goal_distance{0.0};
};

/// Checks every state and every motion of the path.
ValidateReport computeValidate(const ValidateOptions& o) {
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
  const CheckCounters checks0 = checker.counters();
  ValidateReport r{.problem = pb.name,
                   .cfg = o.cfg,
                   .path = o.path,
                   .resolution_scale = scale,
                   .translation_segment = space.translationSegment() * scale,
                   .rotation_segment = space.rotationSegment() * scale,
                   .check = checkPath(checker, path, scale)};
  r.checks = checker.counters() - checks0;
  r.start_distance = space.distance(path.front(), pb.start);
  r.goal_distance = space.distance(path.back(), pb.goal);
  return r;
}

void printJson(const ValidateReport& r) {
  nlohmann::json j;
  j["problem"] = r.problem;
  j["cfg"] = r.cfg;
  j["path"] = r.path;
  j["resolution_scale"] = r.resolution_scale;
  j["translation_segment"] = r.translation_segment;
  j["rotation_segment"] = r.rotation_segment;
  j["states"] = r.check.states;
  j["invalid_states"] = r.check.invalid_states;
  j["motions"] = r.check.motions;
  j["invalid_motions"] = r.check.invalid_motions;
  putFields(j, r.checks);
  j["start_distance"] = r.start_distance;
  j["goal_distance"] = r.goal_distance;
  j["valid"] = r.check.valid();
  if (const std::optional<PathFault>& first = r.check.first) {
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
}

void printText(const ValidateReport& r) {
  std::cout << "problem:    " << r.problem << " (" << r.cfg << ")\n"
            << "path:       " << r.path << ": " << r.check.states << " states, "
            << r.check.states - 1 << " motions\n"
            << "resolution: scale " << r.resolution_scale << ": longest valid segment "
            << r.translation_segment << " (translation), " << r.rotation_segment
            << " rad (rotation)\n"
            << "states:     " << r.check.states << " checked, " << r.check.invalid_states
            << " invalid\n"
            << "motions:    " << r.check.motions << " checked, " << r.check.invalid_motions
            << " invalid (" << r.checks.state_checks << " state checks, " << r.checks.fcl_calls
            << " FCL calls)\n"
            << "ends:       start gap " << r.start_distance << ", goal gap " << r.goal_distance
            << "\n";
  if (const std::optional<PathFault>& first = r.check.first) {
    std::cout << "first collision: segment " << first->segment << " (states " << first->segment
              << " -> " << first->segment + 1 << ") at t = " << first->t;
    if (first->state) std::cout << " (path state " << *first->state << ")";
    std::cout << ": " << describe(first->reason) << " at pose " << poseText(first->pose) << "\n";
  }
  std::cout << (r.check.valid() ? "valid" : "INVALID") << "\n";
}

int runValidate(const ValidateOptions& o) {
  const ValidateReport r = computeValidate(o);
  printReport(r, o.json);
  return r.check.valid() ? kExitSolved : kExitPathInvalid;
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
                     "scale of OMPL's longest valid segment (1 = OMPL's default, 0.1 = 10x "
                     "finer; 0 < scale <= 1e6)")
          ->capture_default_str();
      sub.add_flag("--json", o->json, "print one JSON object");
      sub.footer("Exit status: 0 the path is valid, 1 it is not, 2 bad input.");
      return [o] { return runValidate(*o); };
    });

}  // namespace
}  // namespace voxprm::cli
