// RRT-Connect with voxel-guided targets.
//
// Paper: Kuffner & LaValle, "RRT-Connect: An efficient approach to single-query path planning",
// ICRA 2000 (the balanced bidirectional RRT: each iteration one tree extends one step toward a
// random target and the other tree then extends toward the new vertex until it reaches it or is
// trapped; the trees swap roles every iteration). OMPL's RRTConnect is this algorithm.
//
// Method. Two trees, rooted at the start and the goal. Iteration i draws its target from its own
// stream target_root.fork(i): with probability kUniformShare a uniform pose in the bounds
// (unchecked, the RRT's Voronoi bias toward the unexplored), else a valid pose from the planner's
// sampler; with `voxel` those are the voxel-guided draws (medial and swept passage candidates
// with passage-aligned rotations, Gaussian pairs, and from 3000 draws on bridge tests near the
// walls), which put targets in the narrow places a uniform target almost never lands in. The
// tree of the iteration, the one with fewer vertices (the start tree on a tie: the balanced form;
// swapping every iteration, as the paper and OMPL do, gives a tree in open space half of the
// iterations while the other is trapped in a narrow region: on alpha-1.1, seed 1, 20 s, 17285
// goal-tree vertices against 1774), extends from its nearest live vertex toward the target by at
// most kStepSegments segments of OMPL's motion resolution (in each component: translation
// kStepSegments x 0.01 of the bounds diagonal, rotation kStepSegments x 0.01 x pi/2), the nearest
// in the PRM's robot-aware metric (a rotation counts as far as it moves the robot's surface;
// RoadmapBuilder::neighborRotationWeight). The step's states are checked in order (firstInvalid)
// and the step is cut at the last valid state before the first invalid one ("extend to contact": in
// a narrow passage most steps collide, and the part before the collision is progress a plain
// RRT-Connect step would throw away). When the step advanced, the other tree extends toward the new
// vertex, step after step, until it reaches it (a path) or is trapped (no valid state in its next
// step).
//
// A path: the start tree's chain to the joining vertex, then the goal tree's chain from its copy
// of it, shortcut (path_tools' shortcutPath, stream query_root.fork(q) for the q-th candidate)
// and re-validated at the fine resolution (invalidSegments at revalidate_scale, 10x finer by
// default), exactly as the PRM's query does (RoadmapBuilder::findPath): the shortcut path if it
// passes, else the unshortcut one; if that fails too, each failing segment is a tree edge, and
// the subtree below it is cut off (its vertices stay, marked dead: no nearest-neighbour query
// returns them again), and the trees grow on.
//
// Correctness. Every tree edge's states, at spacing at most the motion resolution, were checked
// valid (the states j/n, j <= the cut, of the step's motion), so the chains are paths valid at
// OMPL's resolution; the shortcut keeps validity (path_tools.h). A path is returned only after
// invalidSegments(.., revalidate_scale) found no failing segment just before, so a path failing
// the fine check is never reported. Each rejected candidate cuts at least one edge of a tree
// off, so the same candidate never returns. Probabilistic completeness is RRT-Connect's (Kuffner
// & LaValle: the uniform share alone keeps the trees' Voronoi bias); the sampler's targets only
// change which places are reached sooner.
//
// Determinism. One thread grows the trees (RRT-Connect is sequential); target i is a function
// of (seed, i) and of the sampler's batch count (beginBatch every batch_size iterations, as the
// PRM tells its samplers), nearest neighbours are exact with ties by index, and the fine
// re-check's answer does not depend on its threads. So a solved result (path, trees, counters
// but times) depends on the seed and settings only, not on the thread count; the clock decides
// only where a timed-out run stops.
//
// Cost per iteration: one target (uniform: none; the sampler's: up to its attempt budget of
// checks, mostly settled by the certifier), one nearest-neighbour query per extension step
// (kd-tree, sub-linear), and up to kStepSegments state checks per step. A candidate path costs
// the shortcut's motion checks and a fine check of its states. Memory: one pose, one parent
// and one kd-tree entry per vertex.
#include "voxprm/planning/rrt_connect.h"

#include <algorithm>
#include <limits>
#include <string>

#include "voxprm/core/error.h"
#include "voxprm/core/timer.h"
#include "voxprm/planning/path_tools.h"
#include "voxprm/planning/roadmap_builder.h"

namespace voxprm {

namespace {
// Chosen on alpha-1.1 and alpha-1.5 (docs/benchmarks.md, "The alpha puzzles at 1.1 and 1.0").
constexpr double kUniformShare = 0.5;
constexpr double kStepSegments = 10.0;

std::string invalidMessage(const char* which, Validity v) {
  return std::string(which) + " pose is invalid: " +
         (v == Validity::kOutOfBounds ? "out of bounds" : "in contact with the world");
}
}  // namespace

RrtConnect::RrtConnect(PlanningContext context, const PlannerConfig& config)
    : context_(std::move(context)),
      config_(config),
      checker_(*context_.checker),
      nn_space_(checker_.space().bounds(),
                Se3Weights{checker_.space().weights().translation,
                           RoadmapBuilder::neighborRotationWeight(checker_, config)},
                checker_.space().segmentFraction()),
      target_root_(Rng(config.seed).fork(0)),
      query_root_(Rng(config.seed).fork(1)) {
  VOXPRM_DEMAND(context_.sampler != nullptr, "a planner needs a sampler allocator");
  sampler_ = context_.sampler();
  VOXPRM_DEMAND(sampler_ != nullptr, "the sampler allocator returned no sampler");
  clear();
}

RrtConnect::~RrtConnect() = default;

void RrtConnect::clear() {
  for (Tree& t : trees_) {
    t.poses.clear();
    t.parent.clear();
    t.dead.clear();
    t.nn = std::make_unique<Se3NearestNeighbors>(nn_space_);
  }
  iterations_ = 0;
  queries_ = 0;
  started_ = false;
  solution_.reset();
  sampler_->resetStats();
}

std::uint32_t RrtConnect::addVertex(Tree& tree, const Pose& x, std::uint32_t parent) {
  const auto v = static_cast<std::uint32_t>(tree.poses.size());
  tree.poses.push_back(x);
  tree.parent.push_back(parent);
  tree.dead.push_back(0);
  tree.nn->add(x);
  return v;
}

std::uint32_t RrtConnect::nearestLive(const Tree& tree, const Pose& x) const {
  // Dead vertices are the rare subtrees cut by a failed fine check; the root never dies.
  for (std::size_t k = 1;; k *= 4) {
    for (const Neighbor& n : tree.nn->nearest(x, k))
      if (!tree.dead[n.index]) return n.index;
    VOXPRM_DEMAND(k < tree.poses.size(), "a tree without a live vertex");
  }
}

void RrtConnect::cutSubtree(Tree& tree, std::uint32_t v) {
  tree.dead[v] = 1;
  for (std::size_t u = v + 1; u < tree.poses.size(); ++u)
    if (tree.dead[tree.parent[u]]) tree.dead[u] = 1;
}

RrtConnect::Extend RrtConnect::extend(int t, const Pose& target) {
  Tree& tree = trees_[t];
  const std::uint32_t near = nearestLive(tree, target);
  const Pose from = tree.poses[near];
  const Se3Space& space = checker_.space();
  const double step = kStepSegments;
  double f = 1.0;
  const double dt = (target.p - from.p).norm(), dr = rotationDistance(from.q, target.q);
  if (dt > 0) f = std::min(f, step * space.translationSegment() / dt);
  if (dr > 0) f = std::min(f, step * space.rotationSegment() / dr);
  if (dt == 0 && dr == 0) {  // there already: never added twice
    last_added_ = near;
    return Extend::kReached;
  }
  const bool whole = f >= 1.0;
  const Pose to = whole ? target : space.interpolate(from, target, f);
  const MotionFault fault = checker_.firstInvalid(from, to);
  if (fault.valid) {
    last_added_ = addVertex(tree, to, near);
    return whole ? Extend::kReached : Extend::kAdvanced;
  }
  if (fault.index <= 1) return Extend::kTrapped;
  // The last valid state, computed as firstInvalid computed it.
  const Pose stop =
      space.interpolate(from, to, static_cast<double>(fault.index - 1) / fault.segments);
  last_added_ = addVertex(tree, stop, near);
  return Extend::kAdvanced;
}

bool RrtConnect::finishPath(std::uint32_t a, std::uint32_t b, PlanStats& stats,
                            std::vector<Pose>& path) {
  // raw[i] -> raw[i + 1] is the edge into vertex edge_child[i] of tree edge_tree[i].
  std::vector<Pose> raw;
  std::vector<int> edge_tree;
  std::vector<std::uint32_t> edge_child;
  std::vector<std::uint32_t> chain;
  for (std::uint32_t v = a;; v = trees_[0].parent[v]) {
    chain.push_back(v);
    if (v == 0) break;
  }
  std::reverse(chain.begin(), chain.end());
  for (std::size_t i = 0; i < chain.size(); ++i) {
    raw.push_back(trees_[0].poses[chain[i]]);
    if (i > 0) {
      edge_tree.push_back(0);
      edge_child.push_back(chain[i]);
    }
  }
  for (std::uint32_t v = b; v != 0; v = trees_[1].parent[v]) {
    raw.push_back(trees_[1].poses[trees_[1].parent[v]]);
    edge_tree.push_back(1);
    edge_child.push_back(v);
  }
  ++stats.queries;
  Rng rng = query_root_.fork(queries_++);
  std::vector<Pose> smooth = shortcutPath(checker_, raw, rng, config_.shortcut_attempts);
  if (invalidSegments(checker_, smooth, config_.revalidate_scale, config_.threads).empty()) {
    simplifyFound(checker_, config_, smooth, rng, stats);
    path = std::move(smooth);
    return true;
  }
  ++stats.rejected_paths;
  const auto bad = invalidSegments(checker_, raw, config_.revalidate_scale, config_.threads);
  if (bad.empty()) {
    path = std::move(raw);
    return true;
  }
  ++stats.rejected_paths;
  for (const std::size_t s : bad) cutSubtree(trees_[edge_tree[s]], edge_child[s]);
  return false;
}

PlanResult RrtConnect::solve(const Deadline& deadline) {
  return solve(deadline, std::numeric_limits<std::uint64_t>::max());
}

PlanResult RrtConnect::solve(const Deadline& deadline, std::uint64_t max_batches) {
  Stopwatch watch;
  const CheckCounters checks0 = checker_.counters();
  const SamplerStats sampler0 = sampler_->stats();
  PlanResult result;
  result.stats.preprocess_s = context_.preprocess_s;
  auto finish = [&](PlanStatus status) {
    result.status = status;
    PlanStats& s = result.stats;
    s.checks = checker_.counters() - checks0;
    s.sampler = sampler_->stats();
    s.sampler -= sampler0;
    s.roadmap_vertices = trees_[0].poses.size() + trees_[1].poses.size();
    s.roadmap_edges = s.roadmap_vertices >= 2 ? s.roadmap_vertices - 2 : 0;
    s.path_states = result.path.size();
    s.path_length = pathLength(checker_.space(), result.path);
    s.solve_s = watch.seconds();
    return std::move(result);
  };

  if (!started_) {
    if (const Validity v = checker_.classify(context_.start); v != Validity::kValid) {
      result.message = invalidMessage("start", v);
      return finish(PlanStatus::kInvalidStart);
    }
    if (const Validity v = checker_.classify(context_.goal); v != Validity::kValid) {
      result.message = invalidMessage("goal", v);
      return finish(PlanStatus::kInvalidGoal);
    }
  }
  if (solution_) {  // solved before: the trees hold it still
    result.path = *solution_;
    return finish(PlanStatus::kSolved);
  }
  if (deadline.expired()) return finish(PlanStatus::kTimeout);
  if (!started_) {
    addVertex(trees_[0], context_.start, 0);
    addVertex(trees_[1], context_.goal, 0);
    started_ = true;
    // The straight motion first, as the PRM's first edge (both ends checked valid).
    if (checker_.checkEdge(context_.start, context_.goal)) {
      Stopwatch querying;
      const Pose goal = context_.goal;
      const std::uint32_t g = addVertex(trees_[0], goal, 0);
      const bool found = finishPath(g, 0, result.stats, result.path);
      result.stats.query_s += querying.seconds();
      if (found) {
        solution_ = result.path;
        return finish(PlanStatus::kSolved);
      }
    }
  }

  const Aabb& bounds = checker_.space().bounds();
  const std::size_t batch = config_.batch_size;
  // The budget in iterations, saturated (max_batches is "no budget" from solve(deadline)).
  const std::uint64_t budget = max_batches > std::numeric_limits<std::uint64_t>::max() / batch
                                   ? std::numeric_limits<std::uint64_t>::max()
                                   : max_batches * batch;
  for (std::uint64_t done = 0; done < budget && !deadline.expired(); ++done) {
    const std::uint64_t i = iterations_++;
    if (i % batch == 0) {
      if (i > 0) {
        ++result.stats.batches;
        if (config_.progress != nullptr) config_.progress->add(batch);
      }
      sampler_->beginBatch(i);
    }
    Stopwatch sampling;
    Rng rng = target_root_.fork(i);
    Pose target;
    bool ok = true;
    if (rng.uniform01() < kUniformShare)
      target = Pose{rng.inBox(bounds), rng.rotation()};  // braces: position drawn first
    else
      ok = sampler_->sample(rng, target);
    ++result.stats.samples_drawn;
    result.stats.sampling_s += sampling.seconds();
    if (!ok) {
      ++result.stats.samples_failed;
      continue;
    }
    Stopwatch connecting;
    // Balanced: the smaller tree extends (the start tree on a tie).
    const int t = trees_[1].poses.size() < trees_[0].poses.size() ? 1 : 0;
    if (extend(t, target) == Extend::kTrapped) {
      result.stats.connect_s += connecting.seconds();
      continue;
    }
    const std::uint32_t joint = last_added_;
    const Pose q = trees_[t].poses[joint];
    Extend e = Extend::kAdvanced;
    while (e == Extend::kAdvanced && !deadline.expired()) e = extend(1 - t, q);
    result.stats.connect_s += connecting.seconds();
    if (e != Extend::kReached) continue;
    Stopwatch querying;
    const std::uint32_t other = last_added_;
    const bool found = t == 0 ? finishPath(joint, other, result.stats, result.path)
                              : finishPath(other, joint, result.stats, result.path);
    result.stats.query_s += querying.seconds();
    if (found) {
      solution_ = result.path;
      return finish(PlanStatus::kSolved);
    }
  }
  return finish(PlanStatus::kTimeout);
}

}  // namespace voxprm
