// PRM, PRM* and LazyPRM on a batched roadmap builder.
//
// Papers: Kavraki, Svestka, Latombe, Overmars, "Probabilistic roadmaps for path planning in
// high-dimensional configuration spaces", IEEE T-RA 1996 (PRM); Karaman & Frazzoli,
// "Sampling-based algorithms for optimal motion planning", IJRR 2011 (PRM*, k-nearest form with
// OMPL's constant k = e + e/d, d = 6); Bohlin & Kavraki, "Path planning using lazy PRM",
// ICRA 2000 (LazyPRM). Connection as OMPL 1.5's PRM: a new vertex tries its k nearest
// neighbours, whatever their component.
//
// Algorithm. The roadmap grows in batches of B samples. A batch (1) draws B valid samples in
// parallel, sample j of the run from its own stream sample_root.fork(j); (2) finds, in sample
// order, each new vertex's k nearest among the roadmap and the batch's earlier samples (exact:
// the kd-tree for the roadmap, a scan for the batch, merged by (distance, index)); (3) checks
// all candidate edges in parallel (PRM, PRM*) - each check is a pure function of its two poses;
// (4) commits the batch in sample order. A batch is atomic: when the deadline passes during
// (1) or (3) it is discarded and the roadmap is as before. After each batch, when union-find
// says start and goal may be connected, the query runs: A* (SE(3) distance heuristic); for
// LazyPRM the path's unchecked edges are checked (in parallel), invalid ones removed, and A*
// repeats; a path whose edges are all valid is shortcut (seeded stream query_root.fork(q)) and
// re-validated at the fine resolution; if the shortcut path fails, the unshortcut path is
// re-validated; if that fails too, its failing edges leave the roadmap and A* repeats. When A*
// finds nothing, the components are rebuilt (exact again) and the roadmap grows on.
//
// Correctness: every returned path passed invalidSegments(.., revalidate_scale) == {} just
// before it is returned, so a path failing the fine check is never reported. A* is exact on the
// current graph, so a connected start and goal always yield a candidate; every rejected
// candidate removes at least one edge (or, for LazyPRM, invalid edges), so the query ends.
//
// Determinism: nothing depends on the thread count or on which thread did what (per-sample
// streams, ordered merges, pure checks). The clock only decides how many whole batches run
// and whether a LazyPRM query is cut short. So from a cleared planner, a solved result (path,
// roadmap, counters except times) is the same for the same seed and config with any number of
// threads; a timed-out run's roadmap is the first N batches' for some N.
//
// Cost per batch: B samples (<= 100 checks each with the uniform sampler), B kd-tree k-NN
// queries (sub-linear, see nearest_neighbors.h) plus B^2/2 distances, B k motion checks.
#include "voxprm/planning/prm.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>

#include "voxprm/core/error.h"
#include "voxprm/core/parallel.h"
#include "voxprm/planning/path_tools.h"

namespace voxprm {

namespace {
constexpr unsigned kPrmNeighbors = 10;     // OMPL PRM's magic::DEFAULT_NEAREST_NEIGHBORS
constexpr unsigned kLazyPrmNeighbors = 5;  // OMPL LazyPRM's DEFAULT_NEAREST_NEIGHBORS_LAZY
constexpr double kSe3Dimension = 6.0;

std::string invalidMessage(const char* which, Validity v) {
  return std::string(which) + " pose is invalid: " +
         (v == Validity::kOutOfBounds ? "out of bounds" : "in contact with the world");
}
}  // namespace

Prm::Prm(PrmVariant variant, PlanningContext context, const PlannerConfig& config)
    : variant_(variant),
      context_(std::move(context)),
      config_(config),
      checker_(*context_.checker),
      roadmap_(checker_.space()),
      nn_(checker_.space()),
      sample_root_(Rng(config.seed).fork(0)),
      query_root_(Rng(config.seed).fork(1)) {
  VOXPRM_DEMAND(context_.sampler != nullptr, "a planner needs a sampler allocator");
  VOXPRM_DEMAND(config_.threads > 0 && config_.batch_size > 0, "planner config not validated");
  for (unsigned t = 0; t < config_.threads; ++t) {
    samplers_.push_back(context_.sampler());
    VOXPRM_DEMAND(samplers_.back() != nullptr, "the sampler allocator returned no sampler");
  }
}

Prm::~Prm() = default;

std::string_view Prm::name() const {
  switch (variant_) {
    case PrmVariant::kPrm:
      return "prm";
    case PrmVariant::kPrmStar:
      return "prmstar";
    case PrmVariant::kLazyPrm:
      return "lazyprm";
  }
  return "prm";
}

void Prm::clear() {
  roadmap_.clear();
  nn_.clear();
  next_sample_ = 0;
  next_query_ = 0;
  started_ = false;
}

std::size_t Prm::neighborCount(std::size_t existing) const {
  if (variant_ == PrmVariant::kPrmStar) {
    const double k_star = std::numbers::e + std::numbers::e / kSe3Dimension;
    return static_cast<std::size_t>(
        std::ceil(k_star * std::log(static_cast<double>(existing) + 1)));
  }
  if (config_.neighbors > 0) return config_.neighbors;
  return variant_ == PrmVariant::kLazyPrm ? kLazyPrmNeighbors : kPrmNeighbors;
}

void Prm::connectStartGoal() {
  // As OMPL adds start and goal as milestones: the goal's only possible neighbour is the start.
  roadmap_.addVertex(context_.start);
  nn_.add(context_.start);
  roadmap_.addVertex(context_.goal);
  nn_.add(context_.goal);
  if (variant_ == PrmVariant::kLazyPrm)
    roadmap_.addEdge(0, 1, EdgeState::kUnchecked);
  else if (checker_.checkMotion(context_.start, context_.goal))
    roadmap_.addEdge(0, 1, EdgeState::kValid);
  started_ = true;
}

bool Prm::addBatch(const Deadline& deadline, PlanStats& stats) {
  const std::size_t batch = config_.batch_size;
  const unsigned threads = config_.threads;
  std::vector<Pose> drawn(batch);
  std::vector<char> ok(batch, 0);
  std::atomic<bool> aborted{false};

  Stopwatch sampling;
  parallelBlocks(batch, threads, [&](std::size_t b, std::size_t e, unsigned t) {
    for (std::size_t i = b; i < e; ++i) {
      if (aborted.load(std::memory_order_relaxed) || deadline.expired()) {
        aborted = true;
        return;
      }
      Rng rng = sample_root_.fork(next_sample_ + i);
      ok[i] = samplers_[t]->sample(rng, drawn[i]) ? 1 : 0;
    }
  });
  stats.sampling_s += sampling.seconds();
  if (aborted) return false;

  Stopwatch connecting;
  std::vector<Pose> fresh;
  for (std::size_t i = 0; i < batch; ++i)
    if (ok[i]) fresh.push_back(drawn[i]);
  const auto base = static_cast<std::uint32_t>(roadmap_.vertexCount());
  auto poseOf = [&](std::uint32_t v) -> const Pose& {
    return v >= base ? fresh[v - base] : roadmap_.pose(v);
  };
  struct Candidate {
    std::uint32_t from, to;  // neighbour, new vertex
  };
  std::vector<Candidate> candidates;
  const Se3Space& space = checker_.space();
  for (std::size_t j = 0; j < fresh.size(); ++j) {
    const std::size_t k = neighborCount(base + j);
    std::vector<Neighbor> near = nn_.nearest(fresh[j], k);
    for (std::size_t m = 0; m < j; ++m)
      near.push_back({static_cast<std::uint32_t>(base + m), space.distance(fresh[j], fresh[m])});
    std::sort(near.begin(), near.end());
    if (near.size() > k) near.resize(k);
    for (const auto& n : near)
      candidates.push_back({n.index, static_cast<std::uint32_t>(base + j)});
  }

  std::vector<char> valid(candidates.size(), 1);
  if (variant_ != PrmVariant::kLazyPrm) {
    parallelBlocks(candidates.size(), threads, [&](std::size_t b, std::size_t e, unsigned) {
      for (std::size_t i = b; i < e; ++i) {
        if (aborted.load(std::memory_order_relaxed) || deadline.expired()) {
          aborted = true;
          return;
        }
        valid[i] =
            checker_.checkMotion(poseOf(candidates[i].from), poseOf(candidates[i].to)) ? 1 : 0;
      }
    });
  }
  if (aborted) {
    stats.connect_s += connecting.seconds();
    return false;
  }

  for (const auto& x : fresh) {
    roadmap_.addVertex(x);
    nn_.add(x);
  }
  const EdgeState state =
      variant_ == PrmVariant::kLazyPrm ? EdgeState::kUnchecked : EdgeState::kValid;
  for (std::size_t i = 0; i < candidates.size(); ++i)
    if (valid[i]) roadmap_.addEdge(candidates[i].from, candidates[i].to, state);
  next_sample_ += batch;
  ++stats.batches;
  if (config_.progress != nullptr) config_.progress->add(batch);
  stats.samples_drawn += batch;
  stats.samples_failed += batch - fresh.size();
  stats.connect_s += connecting.seconds();
  return true;
}

Prm::QueryOutcome Prm::query(const Deadline& deadline, PlanResult& result) {
  PlanStats& stats = result.stats;
  for (bool first = true;; first = false) {
    if (!first && deadline.expired()) return QueryOutcome::kAborted;
    ++stats.queries;
    const auto vertices = roadmap_.shortestPath(0, 1);
    if (!vertices) {
      roadmap_.rebuildComponents();
      return QueryOutcome::kDisconnected;
    }
    if (variant_ == PrmVariant::kLazyPrm) {
      std::vector<std::size_t> unchecked;
      for (std::size_t i = 0; i + 1 < vertices->size(); ++i)
        if (roadmap_.edgeState((*vertices)[i], (*vertices)[i + 1]) == EdgeState::kUnchecked)
          unchecked.push_back(i);
      std::vector<char> valid(unchecked.size(), 0);
      parallelBlocks(unchecked.size(), config_.threads,
                     [&](std::size_t b, std::size_t e, unsigned) {
                       for (std::size_t i = b; i < e; ++i) {
                         const std::size_t s = unchecked[i];
                         valid[i] = checker_.checkMotion(roadmap_.pose((*vertices)[s]),
                                                         roadmap_.pose((*vertices)[s + 1]))
                                        ? 1
                                        : 0;
                       }
                     });
      bool all_valid = true;
      for (std::size_t i = 0; i < unchecked.size(); ++i) {
        const auto u = (*vertices)[unchecked[i]], v = (*vertices)[unchecked[i] + 1];
        if (valid[i]) {
          roadmap_.setEdgeState(u, v, EdgeState::kValid);
        } else {
          roadmap_.removeEdge(u, v);
          all_valid = false;
        }
      }
      if (!all_valid) continue;
    }

    std::vector<Pose> raw;
    raw.reserve(vertices->size());
    for (auto v : *vertices) raw.push_back(roadmap_.pose(v));
    Rng rng = query_root_.fork(next_query_++);
    std::vector<Pose> smooth = shortcutPath(checker_, raw, rng, config_.shortcut_attempts);
    if (invalidSegments(checker_, smooth, config_.revalidate_scale, config_.threads).empty()) {
      result.path = std::move(smooth);
      return QueryOutcome::kFound;
    }
    ++stats.rejected_paths;
    const auto bad = invalidSegments(checker_, raw, config_.revalidate_scale, config_.threads);
    if (bad.empty()) {
      result.path = std::move(raw);
      return QueryOutcome::kFound;
    }
    ++stats.rejected_paths;
    for (auto s : bad) roadmap_.removeEdge((*vertices)[s], (*vertices)[s + 1]);
  }
}

PlanResult Prm::solve(const Deadline& deadline) {
  Stopwatch watch;
  const std::uint64_t checks0 = checker_.stateChecks(), fcl0 = checker_.fclCalls(),
                      motions0 = checker_.motionChecks();
  PlanResult result;
  result.stats.preprocess_s = context_.preprocess_s;
  auto samplerTotals = [this] {
    SamplerStats total;
    for (const auto& s : samplers_) total += s->stats();
    return total;
  };
  const SamplerStats sampler0 = samplerTotals();
  auto finish = [&](PlanStatus status) {
    result.status = status;
    PlanStats& s = result.stats;
    s.state_checks = checker_.stateChecks() - checks0;
    s.fcl_calls = checker_.fclCalls() - fcl0;
    s.motion_checks = checker_.motionChecks() - motions0;
    const SamplerStats sampler1 = samplerTotals();
    s.sampler.calls = sampler1.calls - sampler0.calls;
    s.sampler.successes = sampler1.successes - sampler0.successes;
    s.sampler.attempts = sampler1.attempts - sampler0.attempts;
    s.sampler.validity_checks = sampler1.validity_checks - sampler0.validity_checks;
    s.roadmap_vertices = roadmap_.vertexCount();
    s.roadmap_edges = roadmap_.edgeCount();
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
  if (deadline.expired()) return finish(PlanStatus::kTimeout);
  if (!started_) connectStartGoal();

  auto tryQuery = [&] {
    if (!roadmap_.maybeConnected(0, 1)) return QueryOutcome::kDisconnected;
    Stopwatch querying;
    const QueryOutcome outcome = query(deadline, result);
    result.stats.query_s += querying.seconds();
    return outcome;
  };
  for (;;) {
    const QueryOutcome outcome = tryQuery();
    if (outcome == QueryOutcome::kFound) return finish(PlanStatus::kSolved);
    if (outcome == QueryOutcome::kAborted || deadline.expired()) break;
    if (!addBatch(deadline, result.stats)) break;
  }
  return finish(PlanStatus::kTimeout);
}

}  // namespace voxprm
