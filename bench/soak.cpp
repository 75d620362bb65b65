// Soak: many complete plans in one process, to show that nothing crashes, leaks or grows.
//
// Each plan does the whole pipeline from scratch: load the problem (OMPL.app's Easy from
// data/omplapp, or a synthetic wall with a hole built in code), make the checker, prepare the
// sampler (voxel samplers build their voxel map), make the planner and solve under a short time
// limit. The problem, sampler, planner, thread count and seed of each plan come from one seeded
// stream, so a run is repeatable. Every solved path is re-checked (it starts at the start, ends
// at the goal, and each segment passes checkMotion at 10x the motion resolution).
//
// Memory is sampled every --report-every plans, between two plans (everything a plan made is
// destroyed): the resident set size (VmRSS), the heap in use (bytes the program holds: glibc's
// mallinfo2() uordblks + hblkhd, or ASan's allocated bytes under ASan, its quarantine excluded)
// and the heap held (what the allocator took from the system: arena + hblkhd, or ASan's heap
// size). After the first --warmup plans (allocator pools, per-thread caches, the ASan quarantine
// fill) a least-squares line through the samples gives each figure's growth in MB per 1000
// plans. A leak shows as heap in use that keeps growing: the run fails when that slope exceeds
// --max-heap-slope-mb (default 1 MB per 1000 plans, i.e. about 1 KB lost per plan; measured:
// +0.006 in Release, +0.001 under ASan, docs/benchmarks.md "Soak"), judged when the fit spans at
// least 500 plans. RSS also counts freed memory
// the allocator keeps (glibc's dynamic mmap threshold, ASan's quarantine and size classes), so it
// is bounded, not fitted: it must stay within --max-growth-mb of its value at the end of the
// warm-up. At the end, under glibc, malloc_trim(0) shows how much of the RSS was free memory the
// allocator kept.
// Under ASan (scripts/soak.sh) a memory error aborts and LeakSanitizer reports any leak at exit.
// Under valgrind's massif, --massif-snapshots P writes a detailed snapshot (the heap tree between
// two plans) to the file P<plan> at each report (scripts/soak.sh --massif).
// Usage: voxprm_bench_soak [--plans N] [--seed S] [--time-limit S] [--report-every N]
//                          [--warmup N] [--max-growth-mb M] [--max-heap-slope-mb M]
//                          [--massif-snapshots P]
// Exit: 0 clean, 1 an invalid path, RSS growth over the bound or a heap slope over the bound,
// 2 bad arguments.
#if defined(__SANITIZE_ADDRESS__)
#define VOXPRM_SOAK_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VOXPRM_SOAK_ASAN 1
#endif
#endif

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#if defined(__GLIBC__)  // defined by the C library headers above
#include <malloc.h>
#endif

#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/error.h"
#include "voxprm/core/memory.h"
#include "voxprm/core/rng.h"
#include "voxprm/core/timer.h"
#include "voxprm/planning/planner.h"
#include "voxprm/problem/problem.h"
#include "voxprm/sampling/sampler_registry.h"

#if __has_include(<valgrind/valgrind.h>)
#include <valgrind/valgrind.h>
#define VOXPRM_SOAK_VALGRIND 1
#endif

#if defined(VOXPRM_SOAK_ASAN)
// The sanitizer runtime's allocator statistics (clang's <sanitizer/allocator_interface.h>, which
// GCC does not ship; libasan exports them for both).
extern "C" std::size_t __sanitizer_get_current_allocated_bytes();
extern "C" std::size_t __sanitizer_get_heap_size();
#endif

namespace {

using namespace voxprm;

constexpr double kMb = 1024.0 * 1024.0;
/// The heap slope is judged only over at least this many plans after the warm-up: over fewer,
/// one-time fills (per-thread caches reaching their sizes) would read as a slope.
constexpr int kMinJudgedPlans = 500;

struct MemorySample {
  int plan{0};
  double rss_mb{0};
  double heap_in_use_mb{-1};  // -1: unknown (not glibc nor ASan, or under valgrind)
  double heap_held_mb{-1};
};

bool underValgrind() {
#if defined(VOXPRM_SOAK_VALGRIND)
  return RUNNING_ON_VALGRIND != 0;
#else
  return false;
#endif
}

MemorySample sampleMemory(int plan) {
  MemorySample m;
  m.plan = plan;
  m.rss_mb = static_cast<double>(currentRssBytes()) / kMb;
  if (underValgrind()) return m;  // its malloc replaces glibc's: mallinfo2() reads zeros
#if defined(VOXPRM_SOAK_ASAN)
  m.heap_in_use_mb = static_cast<double>(__sanitizer_get_current_allocated_bytes()) / kMb;
  m.heap_held_mb = static_cast<double>(__sanitizer_get_heap_size()) / kMb;
#elif defined(__GLIBC__)
  const struct mallinfo2 mi = mallinfo2();  // sums over all arenas
  m.heap_in_use_mb = static_cast<double>(mi.uordblks + mi.hblkhd) / kMb;
  m.heap_held_mb = static_cast<double>(mi.arena + mi.hblkhd) / kMb;
#endif
  return m;
}

/// Least-squares slope of value(sample) over the plan number, per 1000 plans.
template <class Value>
double slopePer1000(const std::vector<MemorySample>& samples, Value value) {
  if (samples.size() < 2) return 0;
  double mx = 0, my = 0;
  for (const MemorySample& s : samples) {
    mx += s.plan;
    my += value(s);
  }
  const auto n = static_cast<double>(samples.size());
  mx /= n;
  my /= n;
  double sxy = 0, sxx = 0;
  for (const MemorySample& s : samples) {
    sxy += (s.plan - mx) * (value(s) - my);
    sxx += (s.plan - mx) * (s.plan - mx);
  }
  return sxx > 0 ? 1000.0 * sxy / sxx : 0;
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
  double max_heap_slope_mb{1.0};
  std::string massif_snapshots;  // file name prefix; empty: none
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
    else if (k == "--max-heap-slope-mb")
      a.max_heap_slope_mb = std::stod(v);
    else if (k == "--massif-snapshots")
      a.massif_snapshots = v;
    else
      throw InputError("soak: unknown option '" + std::string(k) + "'");
  }
  if (a.plans < 1 || a.report_every < 1 || a.warmup < 0 || !(a.time_limit_s > 0) ||
      !(a.max_growth_mb >= 0) || !(a.max_heap_slope_mb >= 0))
    throw InputError(
        "soak: --plans, --report-every must be >= 1, --warmup, --max-growth-mb, "
        "--max-heap-slope-mb >= 0, --time-limit > 0");
  return a;
}

enum class Outcome { kSolved, kTimeout, kInvalidPath, kUnexpected };

/// One complete plan; everything it makes is destroyed when it returns.
Outcome runPlan(int i, Rng& rng, const Args& args, const std::string& easy_cfg,
                const std::vector<std::string>& samplers,
                const std::vector<std::string>& planners) {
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
    bool ok = r.path.size() >= 2 && (r.path.front().p - pb.start.p).norm() < 1e-9 &&
              (r.path.back().p - pb.goal.p).norm() < 1e-9;
    for (std::size_t s = 1; ok && s < r.path.size(); ++s)
      ok = checker.checkMotion(r.path[s - 1], r.path[s], 0.1);
    if (ok) return Outcome::kSolved;
    std::printf("soak: plan %d (%s, %s, %s, %u threads, seed %llu) returned an invalid path\n", i,
                pb.name.c_str(), planner_name.c_str(), sampler.c_str(), threads,
                static_cast<unsigned long long>(seed));
    return Outcome::kInvalidPath;
  }
  if (r.status == PlanStatus::kTimeout) return Outcome::kTimeout;
  std::printf("soak: plan %d: unexpected status %s\n", i, std::string(toString(r.status)).c_str());
  return Outcome::kUnexpected;
}

void printSample(const MemorySample& m, double seconds, int solved) {
  std::printf("soak: plan %5d  %8.1f s  solved %5d  rss %7.1f MB", m.plan, seconds, solved,
              m.rss_mb);
  if (m.heap_in_use_mb >= 0)
    std::printf("  heap in use %7.3f MB  held %7.1f MB\n", m.heap_in_use_mb, m.heap_held_mb);
  else
    std::printf("  heap n/a\n");
  std::fflush(stdout);
}

/// Under valgrind's massif, writes a detailed snapshot (the heap tree) to <prefix><plan>.
void massifSnapshot(const std::string& prefix, int plan) {
#if defined(VOXPRM_SOAK_VALGRIND)
  if (prefix.empty() || !underValgrind()) return;
  const std::string command = "detailed_snapshot " + prefix + std::to_string(plan);
  VALGRIND_MONITOR_COMMAND(command.c_str());
#else
  (void)prefix;
  (void)plan;
#endif
}

}  // namespace

int main(int argc, char** argv) try {
  const Args args = parseArgs(argc, argv);
  const std::string easy_cfg = std::string(VOXPRM_DATA_DIR) + "/omplapp/Easy.cfg";
  const std::vector<std::string> samplers{"uniform", "voxel",  "gaussian",
                                          "bridge",  "medial", "obstacle"};
  const std::vector<std::string> planners = roadmapPlannerNames();
  Rng rng(args.seed);
  const Stopwatch wall;
  int solved = 0, invalid = 0;
  const MemorySample first = sampleMemory(0);
  std::printf("soak: %d plans, seed %llu, time limit %.2f s; rss at start %.1f MB\n", args.plans,
              static_cast<unsigned long long>(args.seed), args.time_limit_s, first.rss_mb);

  MemorySample warm = first;
  double rss_max = first.rss_mb, rss_max_after_warmup = 0;
  std::vector<MemorySample> after_warmup;  // the samples at and after the end of the warm-up
  for (int i = 1; i <= args.plans; ++i) {
    const Outcome outcome = runPlan(i, rng, args, easy_cfg, samplers, planners);
    if (outcome == Outcome::kUnexpected) return 1;
    if (outcome == Outcome::kSolved || outcome == Outcome::kInvalidPath) ++solved;
    if (outcome == Outcome::kInvalidPath) ++invalid;

    if (i % args.report_every == 0 || i == args.plans || i == args.warmup) {
      const MemorySample m = sampleMemory(i);
      rss_max = std::max(rss_max, m.rss_mb);
      if (i == args.warmup) warm = m;
      if (i >= args.warmup) after_warmup.push_back(m);
      if (i > args.warmup) rss_max_after_warmup = std::max(rss_max_after_warmup, m.rss_mb);
      printSample(m, wall.seconds(), solved);
      massifSnapshot(args.massif_snapshots, i);
    }
  }
  const MemorySample last = sampleMemory(args.plans);
  std::printf(
      "soak: done: %d plans in %.1f s, %d solved, %d invalid paths; rss first %.1f MB, after "
      "warm-up (plan %d) %.1f MB, last %.1f MB, max %.1f MB\n",
      args.plans, wall.seconds(), solved, invalid, first.rss_mb, args.warmup, warm.rss_mb,
      last.rss_mb, rss_max);
  const bool heap_known = last.heap_in_use_mb >= 0;
  if (heap_known)
    std::printf(
        "soak: heap in use first %.3f MB, after warm-up %.3f MB, last %.3f MB; held last %.1f "
        "MB\n",
        first.heap_in_use_mb, warm.heap_in_use_mb, last.heap_in_use_mb, last.heap_held_mb);
  const bool fitted = args.warmup < args.plans && after_warmup.size() >= 3;
  const double heap_slope =
      slopePer1000(after_warmup, [](const MemorySample& m) { return m.heap_in_use_mb; });
  if (fitted && heap_known)
    std::printf(
        "soak: growth after warm-up (least squares over %zu samples, plans %d-%d), per 1000 plans: "
        "rss %+.2f MB, heap in use %+.3f MB (bound %+.3f), held %+.2f MB\n",
        after_warmup.size(), after_warmup.front().plan, after_warmup.back().plan,
        slopePer1000(after_warmup, [](const MemorySample& m) { return m.rss_mb; }), heap_slope,
        args.max_heap_slope_mb,
        slopePer1000(after_warmup, [](const MemorySample& m) { return m.heap_held_mb; }));
  else if (fitted)
    std::printf(
        "soak: growth after warm-up (least squares over %zu samples), per 1000 plans: rss "
        "%+.2f MB\n",
        after_warmup.size(),
        slopePer1000(after_warmup, [](const MemorySample& m) { return m.rss_mb; }));
#if defined(__GLIBC__) && !defined(VOXPRM_SOAK_ASAN)
  if (heap_known) {
    malloc_trim(0);  // hands free memory back to the system (every arena, not only the top)
    const MemorySample trimmed = sampleMemory(args.plans);
    std::printf("soak: after malloc_trim(0): rss %.1f MB (%+.1f MB), held %.1f MB\n",
                trimmed.rss_mb, trimmed.rss_mb - last.rss_mb, trimmed.heap_held_mb);
  }
#endif
  if (invalid > 0) return 1;
  int status = 0;
  if (args.warmup > 0 && args.warmup < args.plans &&
      rss_max_after_warmup > warm.rss_mb + args.max_growth_mb) {
    std::printf(
        "soak: FAILED: rss grew from %.1f MB to %.1f MB after the warm-up (bound +%.0f MB)\n",
        warm.rss_mb, rss_max_after_warmup, args.max_growth_mb);
    status = 1;
  }
  const bool judged =
      fitted && after_warmup.back().plan - after_warmup.front().plan >= kMinJudgedPlans;
  if (fitted && heap_known && !judged)
    std::printf("soak: heap slope not judged: fewer than %d plans after the warm-up\n",
                kMinJudgedPlans);
  if (judged && heap_known && heap_slope > args.max_heap_slope_mb) {
    std::printf(
        "soak: FAILED: heap in use grows by %.3f MB per 1000 plans after the warm-up (bound %.3f "
        "MB): a leak into reachable memory (a cache, a registry, a container that only grows)\n",
        heap_slope, args.max_heap_slope_mb);
    status = 1;
  }
  return status;
} catch (const voxprm::InputError& e) {
  std::fprintf(stderr, "voxprm_bench_soak: error: %s\n", e.what());
  return 2;
} catch (const std::invalid_argument& e) {  // std::stoi and friends on a non-number
  std::fprintf(stderr, "voxprm_bench_soak: error: bad number (%s)\n", e.what());
  return 2;
}
