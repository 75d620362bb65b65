// Cross-check driver: voxprm's motion validator against OMPL 1.5's own
// ompl::base::DiscreteMotionValidator on the bundled OMPL.app problems. Both use the same
// MeshChecker for states, so any difference is in the segment count, the interpolation or
// the bisection order. For each motion (every stored-solution pair plus random motions) it
// compares the answer, the number of states checked and the segment count; exits 1 on any
// mismatch.
//
//   voxprm_bench_ompl_collision_crosscheck [motions per problem, default 3000]
#include <cstdio>
#include <cstdlib>

#if __has_include(<ompl/base/DiscreteMotionValidator.h>)
#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE3StateSpace.h>

#include <atomic>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/rng.h"
#include "voxprm/problem/problem.h"

namespace {

namespace ob = ompl::base;
using voxprm::Pose;

Pose toPose(const ob::State* s) {
  const auto* x = s->as<ob::SE3StateSpace::StateType>();
  const auto& r = x->rotation();
  return Pose{voxprm::Vec3(x->getX(), x->getY(), x->getZ()), voxprm::Quat(r.w, r.x, r.y, r.z)};
}

void fromPose(const Pose& p, ob::State* s) {
  auto* x = s->as<ob::SE3StateSpace::StateType>();
  x->setXYZ(p.p.x(), p.p.y(), p.p.z());
  x->rotation().x = p.q.x();
  x->rotation().y = p.q.y();
  x->rotation().z = p.q.z();
  x->rotation().w = p.q.w();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace voxprm;
  const int random_motions = argc > 1 ? std::atoi(argv[1]) : 3000;
  const std::filesystem::path data = std::filesystem::path(VOXPRM_DATA_DIR) / "omplapp";
  long total = 0, mismatches = 0;
  for (const char* name : {"Easy", "Twistycool", "cubicles", "bugtrap", "alpha-1.5", "Apartment"}) {
    const Problem pb = loadProblem(data / (std::string(name) + ".cfg"));
    const Se3Space space(pb.bounds);
    const MeshChecker checker(pb.robot, pb.world, space);

    auto ompl_space = std::make_shared<ob::SE3StateSpace>();
    ob::RealVectorBounds bounds(3);
    for (unsigned i = 0; i < 3; ++i) {
      bounds.setLow(i, pb.bounds.min[i]);
      bounds.setHigh(i, pb.bounds.max[i]);
    }
    ompl_space->setBounds(bounds);
    auto si = std::make_shared<ob::SpaceInformation>(ompl_space);
    std::atomic<long> ompl_checks{0};
    si->setStateValidityChecker([&](const ob::State* s) {
      ++ompl_checks;
      return checker.isValid(toPose(s));
    });
    si->setup();
    const ob::DiscreteMotionValidator validator(si);

    std::vector<std::pair<Pose, Pose>> motions;
    const auto path_file = data / (std::string(name) + ".path");
    if (std::filesystem::exists(path_file)) {
      const auto path = readPath(path_file);
      for (std::size_t i = 0; i + 1 < path.size(); ++i) motions.emplace_back(path[i], path[i + 1]);
    }
    Rng rng(2026);
    for (int k = 0; k < random_motions; ++k) {
      const Pose a{rng.inBox(pb.bounds), rng.rotation()};
      const Pose c{rng.inBox(pb.bounds), rng.rotation()};
      motions.emplace_back(a, space.interpolate(a, c, 0.2 * rng.uniform01()));
    }

    ob::State* s1 = si->allocState();
    ob::State* s2 = si->allocState();
    long bad = 0, invalid = 0;
    for (const auto& [a, b] : motions) {
      fromPose(a, s1);
      fromPose(b, s2);
      ompl_checks = 0;
      const bool theirs = validator.checkMotion(s1, s2);
      const long their_checks = ompl_checks.load();
      const unsigned their_segments = ompl_space->validSegmentCount(s1, s2);
      const std::uint64_t before = checker.counters().state_checks;
      const bool ours = checker.checkMotion(a, b);
      const auto our_checks = static_cast<long>(checker.counters().state_checks - before);
      const unsigned our_segments = checker.segmentCount(a, b);
      invalid += !ours;
      if (theirs != ours || their_checks != our_checks || their_segments != our_segments) {
        if (++bad <= 5)
          std::printf(
              "  %s: OMPL %d (%ld states, %u segments), voxprm %d (%ld states, %u segments)\n",
              name, theirs, their_checks, their_segments, ours, our_checks, our_segments);
      }
    }
    si->freeState(s1);
    si->freeState(s2);
    std::printf("%-10s %5zu motions (%ld invalid): %ld mismatches\n", name, motions.size(), invalid,
                bad);
    total += static_cast<long>(motions.size());
    mismatches += bad;
  }
  std::printf("total: %ld motions, %ld mismatches with OMPL's DiscreteMotionValidator\n", total,
              mismatches);
  return mismatches == 0 ? 0 : 1;
}

#else

int main() {
  std::puts(
      "voxprm_bench_ompl_collision_crosscheck: built without OMPL's headers; nothing to compare");
  return 0;
}

#endif
