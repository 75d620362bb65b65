// Plans a bundled OMPL.app problem with an installed voxprm: loads the cfg, voxelizes the world
// (distance field and medial voxels), plans with the voxel-guided PRM, and re-checks the path
// with FCL at 10x the motion resolution. Exit 0 when all of it holds, 1 otherwise.
// Usage: plan_problem [problem.cfg]   (default: the installed Easy.cfg, from voxprm_DATA_DIR)
#include <cstdio>
#include <exception>
#include <string>

#include "voxprm/collision/path_check.h"
#include "voxprm/core/se3.h"
#include "voxprm/core/timer.h"
#include "voxprm/planning/planner.h"
#include "voxprm/problem/planning_setup.h"
#include "voxprm/problem/problem.h"
#include "voxprm/voxel/voxel_map.h"

namespace {

int failures = 0;

void expect(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
  if (!ok) ++failures;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 2) {
    std::fprintf(stderr, "usage: plan_problem [problem.cfg]\n");
    return 2;
  }
  const std::string cfg = argc == 2 ? argv[1] : VOXPRM_DATA_DIR "/omplapp/Easy.cfg";
  try {
    const voxprm::Problem pb = voxprm::loadProblem(cfg);
    expect(!pb.robot.empty() && !pb.world.empty(),
           pb.name + ": robot and world meshes loaded (" + std::to_string(pb.robot.size()) +
               " and " + std::to_string(pb.world.size()) + " triangles)");

    voxprm::VoxelConfig vc;
    vc.cells_longest_axis = 80;  // the voxel sampler's grid and relaxation
    vc.relaxation = 4;
    vc.threads = 2;
    const voxprm::VoxelMap map = voxprm::buildVoxelMap(pb.world, pb.bounds, vc);
    const auto& s = map.stats();
    expect(
        s.occupied_voxels > 0 && s.free_voxels > 0 && s.medial_voxels > 0 && s.max_clearance_m > 0,
        "voxel map: " + std::to_string(s.occupied_voxels) + " occupied, " +
            std::to_string(s.free_voxels) + " free, " + std::to_string(s.medial_voxels) +
            " medial voxels");

    voxprm::PlanningSetup setup(pb, {.sampler = "voxel", .threads = 2});
    voxprm::PlannerConfig config;
    config.threads = 2;
    config.seed = 1;
    auto planner = voxprm::makePlanner("prm", setup.planningContext(), config);
    const voxprm::PlanResult r = planner->solve(voxprm::Deadline(60.0));
    expect(r.status == voxprm::PlanStatus::kSolved,
           "plan: " + std::string(voxprm::toString(r.status)) + ", " +
               std::to_string(r.path.size()) + " states");
    if (r.status == voxprm::PlanStatus::kSolved) {
      const voxprm::Se3Space space(pb.bounds);
      expect(space.distance(r.path.front(), pb.start) < 1e-9 &&
                 space.distance(r.path.back(), pb.goal) < 1e-9,
             "path runs from the start to the goal");
      const voxprm::PathCheck check = voxprm::checkPath(setup.meshChecker(), r.path, 0.1);
      expect(check.valid(), "path valid at 10x the motion resolution (" +
                                std::to_string(check.motions) + " motions)");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plan_problem: %s\n", e.what());
    return 1;
  }
  std::printf("%s\n", failures == 0 ? "plan_problem: all checks passed" : "plan_problem: FAILED");
  return failures == 0 ? 0 : 1;
}
