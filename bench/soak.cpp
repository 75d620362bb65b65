// Soak: many complete plans in one process, to show that nothing crashes, leaks or grows.
//
// Each plan does the whole pipeline from scratch: load the problem (OMPL.app's Easy from
// data/omplapp, or a synthetic wall with a hole built in code), make the checker, prepare the
// sampler (voxel samplers build their voxel map), make the planner and solve under a short time
// limit. The problem, sampler, planner, thread count and seed of each plan come from one seeded
// stream, so a run is repeatable. Every solved path is re-checked (it starts at the start, ends
// at the goal, and each segment passes checkMotion at 10x the motion resolution).
// The resident set size is read from /proc/self/statm every --report-every plans; after the
// first --warmup plans (allocator pools, the ASan quarantine fill) it must stay within
// --max-growth-mb of its value at the end of the warm-up. Run under ASan (scripts/soak.sh), so
// a memory error aborts and LeakSanitizer reports any leak at exit.
// Usage: voxprm_bench_soak [--plans N] [--seed S] [--time-limit S] [--report-every N]
//                          [--warmup N] [--max-growth-mb M]
// Exit: 0 clean, 1 an invalid path or RSS growth over the bound, 2 bad arguments.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/error.h"
#include "voxprm/core/rng.h"
#include "voxprm/core/timer.h"
#include "voxprm/planning/planner.h"
#include "voxprm/problem/problem.h"
#include "voxprm/sampling/sampler_registry.h"

namespace {

using namespace voxprm;

double rssMb() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  statm >> pages_total >> pages_resident;
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) /
         (1024.0 * 1024.0);
}

// A 10 m cube with a 0.4 m wall across x = 5 and a 3 m square hole; a 1 m cube robot.
Problem wallProblem() {
  Problem pb;
  pb.name = "wall";
  pb.robot = makeBox(Vec3::Constant(-0.5), Vec3::Constant(0.5));
  const double x0 = 4.8, x1 = 5.2, h0 = 3.5, h1 = 6.5;
  pb.world.append(makeBox({x0, 0, 0}, {x1, h0, 10}));
  pb.world.append(makeBox({x0, h1, 0}, {x1, 10, 10}));
  pb.world.append(makeBox({x0, h0, 0}, {x1, h1, h0}));
  pb.world.append(makeBox({x0, h0, h1}, {x1, h1, 10}));
  pb.start = Pose{Vec3(2, 2, 2), Quat::Identity()};
  pb.goal = Pose{Vec3(8, 2, 2), Quat::Identity()};
  pb.bounds = Aabb{Vec3::Zero(), Vec3::Constant(10)};
  pb.volume_cfg = pb.bounds;
  return pb;
}

struct Args {
  int plans{1000};
  std::uint64_t seed{1};
  double time_limit_s{2.0};
  int report_every{50};
  int warmup{100};
  double max_growth_mb{64.0};
};

Args parseArgs(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string_view k = argv[i];
    if (i + 1 >= argc) throw InputError("soak: option '" + std::string(k) + "' needs a value");
    const std::string v = argv[++i];
    if (k == "--plans")
      a.plans = std::stoi(v);
    else if (k == "--seed")
      a.seed = std::stoull(v);
    else if (k == "--time-limit")
      a.time_limit_s = std::stod(v);
    else if (k == "--report-every")
      a.report_every = std::stoi(v);
    else if (k == "--warmup")
      a.warmup = std::stoi(v);
    else if (k == "--max-growth-mb")
      a.max_growth_mb = std::stod(v);
    else
      throw InputError("soak: unknown option '" + std::string(k) + "'");
  }
  if (a.plans < 1 || a.report_every < 1 || a.warmup < 0 || !(a.time_limit_s > 0))
    throw InputError("soak: --plans, --report-every must be >= 1, --time-limit > 0");
  return a;
}

}  // namespace

int main(int argc, char** argv) try {
  const Args args = parseArgs(argc, argv);
  const std::string easy_cfg = std::string(VOXPRM_DATA_DIR) + "/omplapp/Easy.cfg";
  const std::vector<std::string> samplers{"uniform", "voxel",  "gaussian",
                                          "bridge",  "medial", "obstacle"};
  const std::vector<std::string> planners = plannerNames();
  Rng rng(args.seed);
  const Stopwatch wall;
  int solved = 0, invalid = 0;
  double rss_warm = 0, rss_max = 0, rss_max_after_warmup = 0;
  const double rss_first = rssMb();
  std::printf("soak: %d plans, seed %llu, time limit %.2f s; rss at start %.1f MB\n", args.plans,
              static_cast<unsigned long long>(args.seed), args.time_limit_s, rss_first);

  for (int i = 1; i <= args.plans; ++i) {
    const bool easy = rng.uniform01() < 0.5;
    const std::string& sampler = samplers[rng.next() % samplers.size()];
    const std::string& planner_name = planners[rng.next() % planners.size()];
    const unsigned threads = 1 + static_cast<unsigned>(rng.next() % 2);
    const std::uint64_t seed = rng.next();

    const Problem pb = easy ? loadProblem(easy_cfg) : wallProblem();
    const Se3Space space(pb.bounds);
    const MeshChecker mesh(pb.robot, pb.world, space);
    // A coarse voxel map (48 cells on the longest axis) keeps a plan's preparation short.
    const SamplerContext context{mesh, pb.robot, pb.world, threads, {pb.start.p, pb.goal.p},
                                 48,   -1,       {}};
    const PreparedSampler prepared = prepareSampler(sampler, context);
    const BoundSampler bound(prepared, mesh);
    const CollisionChecker& checker = bound.checker();
    PlannerConfig config;
    config.threads = threads;
    config.seed = seed;
    auto planner = makePlanner(
        planner_name, PlanningContext{&checker, pb.start, pb.goal, bound.allocator(), 0.0}, config);
    const PlanResult r = planner->solve(Deadline(args.time_limit_s));
    if (r.solved()) {
      ++solved;
      bool ok = r.path.size() >= 2 && (r.path.front().p - pb.start.p).norm() < 1e-9 &&
                (r.path.back().p - pb.goal.p).norm() < 1e-9;
      for (std::size_t s = 1; ok && s < r.path.size(); ++s)
        ok = checker.checkMotion(r.path[s - 1], r.path[s], 0.1);
      if (!ok) {
        ++invalid;
        std::printf("soak: plan %d (%s, %s, %s, %u threads, seed %llu) returned an invalid path\n",
                    i, pb.name.c_str(), planner_name.c_str(), sampler.c_str(), threads,
                    static_cast<unsigned long long>(seed));
      }
    } else if (r.status != PlanStatus::kTimeout) {
      std::printf("soak: plan %d: unexpected status %s\n", i,
                  std::string(toString(r.status)).c_str());
      return 1;
    }

    if (i % args.report_every == 0 || i == args.plans || i == args.warmup) {
      const double rss = rssMb();
      rss_max = std::max(rss_max, rss);
      if (i == args.warmup) rss_warm = rss;
      if (i > args.warmup) rss_max_after_warmup = std::max(rss_max_after_warmup, rss);
      std::printf("soak: plan %4d  %7.1f s  solved %4d  rss %7.1f MB\n", i, wall.seconds(), solved,
                  rss);
      std::fflush(stdout);
    }
  }
  const double rss_last = rssMb();
  std::printf(
      "soak: done: %d plans in %.1f s, %d solved, %d invalid paths; rss first %.1f MB, after "
      "warm-up (plan %d) %.1f MB, last %.1f MB, max %.1f MB\n",
      args.plans, wall.seconds(), solved, invalid, rss_first, args.warmup, rss_warm, rss_last,
      rss_max);
  if (invalid > 0) return 1;
  if (args.warmup > 0 && args.warmup < args.plans &&
      rss_max_after_warmup > rss_warm + args.max_growth_mb) {
    std::printf(
        "soak: FAILED: rss grew from %.1f MB to %.1f MB after the warm-up (bound +%.0f MB)\n",
        rss_warm, rss_max_after_warmup, args.max_growth_mb);
    return 1;
  }
  return 0;
} catch (const voxprm::InputError& e) {
  std::fprintf(stderr, "voxprm_bench_soak: error: %s\n", e.what());
  return 2;
} catch (const std::invalid_argument& e) {  // std::stoi and friends on a non-number
  std::fprintf(stderr, "voxprm_bench_soak: error: bad number (%s)\n", e.what());
  return 2;
}
