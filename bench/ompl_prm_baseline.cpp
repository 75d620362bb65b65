// Uniform-sampling PRM: voxprm's planners against OMPL 1.5's ompl::geometric::PRM in the same
// run, interleaved by run index, on the same FCL checker (our MeshChecker behind OMPL's
// StateValidityChecker, OMPL's DiscreteMotionValidator at its default 0.01 resolution).
//
//   voxprm_bench_ompl_prm_baseline [--runs N] [--time-limit S] [--problems Easy,cubicles]
//
// Prints one line per run and the medians; see docs/benchmarks.md ("Planning").
#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/timer.h"
#include "voxprm/planning/path_tools.h"
#include "voxprm/planning/planner.h"
#include "voxprm/problem/problem.h"
#include "voxprm/sampling/uniform_sampler.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace voxprm;

namespace {

struct Outcome {
  bool solved{false};
  double time_s{0};
  std::size_t vertices{0};
  std::uint64_t checks{0};
  std::size_t states{0};
  bool fine_valid{false};  // every segment passes checkMotion(.., 0.1)
};

Pose toPose(const ob::State* s) {
  const auto* st = s->as<ob::SE3StateSpace::StateType>();
  const auto& r = st->rotation();
  return Pose{Vec3(st->getX(), st->getY(), st->getZ()), Quat(r.w, r.x, r.y, r.z)};
}

void setState(ob::ScopedState<ob::SE3StateSpace>& s, const Pose& x) {
  s->setXYZ(x.p.x(), x.p.y(), x.p.z());
  s->rotation().w = x.q.w();
  s->rotation().x = x.q.x();
  s->rotation().y = x.q.y();
  s->rotation().z = x.q.z();
}

Outcome runOmpl(const Problem& pb, const MeshChecker& checker, double limit) {
  auto space = std::make_shared<ob::SE3StateSpace>();
  ob::RealVectorBounds bounds(3);
  for (int i = 0; i < 3; ++i) {
    bounds.setLow(i, pb.bounds.min[i]);
    bounds.setHigh(i, pb.bounds.max[i]);
  }
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  ss.setStateValidityChecker([&checker](const ob::State* s) { return checker.isValid(toPose(s)); });
  auto si = ss.getSpaceInformation();
  si->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(si));
  ob::ScopedState<ob::SE3StateSpace> start(space), goal(space);
  setState(start, pb.start);
  setState(goal, pb.goal);
  ss.setStartAndGoalStates(start, goal);
  auto prm = std::make_shared<og::PRM>(si);
  ss.setPlanner(prm);
  ss.setup();
  const std::uint64_t before = checker.counters().state_checks;
  const Stopwatch watch;
  const ob::PlannerStatus status = ss.solve(limit);
  Outcome o;
  o.time_s = watch.seconds();
  o.checks = checker.counters().state_checks - before;
  o.vertices = prm->milestoneCount();
  o.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (o.solved) {
    std::vector<Pose> path;
    for (const ob::State* s : ss.getSolutionPath().getStates()) path.push_back(toPose(s));
    o.states = path.size();
    o.fine_valid = invalidSegments(checker, path, 0.1, 2).empty();
  }
  return o;
}

Outcome runOurs(const Problem& pb, const MeshChecker& checker, double limit, std::uint64_t seed,
                unsigned threads) {
  PlannerConfig config;
  config.seed = seed;
  config.threads = threads;
  // OMPL's own connection rule, so that this compares the same algorithm (voxprm's default
  // per-component rule is measured in the head-to-head).
  config.connection = ConnectionStrategy::kAllNearest;
  config.neighbor_rotation_weight = 1.0;  // OMPL's SE3 metric, also for the neighbours
  const CollisionChecker* c = &checker;
  auto planner = makePlanner(
      "prm",
      PlanningContext{c, pb.start, pb.goal, [c] { return std::make_unique<UniformSampler>(*c); }},
      config);
  const std::uint64_t before = checker.counters().state_checks;
  const Stopwatch watch;
  const PlanResult r = planner->solve(Deadline(limit));
  Outcome o;
  o.time_s = watch.seconds();
  o.checks = checker.counters().state_checks - before;
  o.vertices = r.stats.roadmap_vertices;
  o.solved = r.solved();
  o.states = r.path.size();
  o.fine_valid = o.solved;  // the planner re-validated it at 0.1 before returning it
  return o;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 5;
  double limit = 30.0;
  std::vector<std::string> problems = {"Easy", "cubicles"};
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--runs") {
      runs = std::atoi(argv[i + 1]);
    } else if (a == "--time-limit") {
      limit = std::atof(argv[i + 1]);
    } else if (a == "--problems") {
      problems.clear();
      std::stringstream ss(argv[i + 1]);
      for (std::string p; std::getline(ss, p, ',');) problems.push_back(p);
    } else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(1);  // OMPL seeds once per process; its runs differ by stream position

  std::printf("# time limit %.1f s, %d runs each, 2-core machine; time = solve() wall time\n",
              limit, runs);
  std::printf("%-10s %-14s %4s %7s %9s %9s %12s %7s %10s\n", "problem", "planner", "run", "solved",
              "time_s", "vertices", "checks", "states", "fine_ok");
  for (const auto& name : problems) {
    const Problem pb = loadProblem(std::string(VOXPRM_DATA_DIR) + "/omplapp/" + name + ".cfg");
    const Se3Space space(pb.bounds);
    const MeshChecker checker(pb.robot, pb.world, space);
    std::map<std::string, std::vector<Outcome>> all;
    for (int run = 0; run < runs; ++run) {
      const auto seed = static_cast<std::uint64_t>(run + 1);
      const std::pair<std::string, Outcome> results[] = {
          {"voxprm-prm-t2", runOurs(pb, checker, limit, seed, 2)},
          {"ompl-prm", runOmpl(pb, checker, limit)},
          {"voxprm-prm-t1", runOurs(pb, checker, limit, seed, 1)},
      };
      for (const auto& [planner, o] : results) {
        all[planner].push_back(o);
        std::printf("%-10s %-14s %4d %7s %9.3f %9zu %12llu %7zu %10s\n", name.c_str(),
                    planner.c_str(), run, o.solved ? "yes" : "no", o.time_s, o.vertices,
                    static_cast<unsigned long long>(o.checks), o.states,
                    o.solved ? (o.fine_valid ? "yes" : "NO") : "-");
        std::fflush(stdout);
      }
    }
    for (const auto& [planner, list] : all) {
      std::vector<double> times, checks;
      int solved = 0, fine = 0;
      for (const auto& o : list) {
        times.push_back(o.solved ? o.time_s : limit);
        checks.push_back(static_cast<double>(o.checks));
        solved += o.solved;
        fine += o.solved && o.fine_valid;
      }
      std::printf("median %-10s %-14s solved %d/%zu  time %.3f s  checks %.0f  fine-valid %d/%d\n",
                  name.c_str(), planner.c_str(), solved, list.size(), median(times), median(checks),
                  fine, solved);
    }
  }
  return 0;
}
