// The PRM family's construction and query steps (used by Prm and by multi-query roadmaps).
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
#include "voxprm/planning/roadmap_builder.h"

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
}  // namespace

RoadmapBuilder::RoadmapBuilder(PrmVariant variant, const CollisionChecker& checker,
                               const StateSamplerAllocator& sampler, const PlannerConfig& config)
    : variant_(variant),
      checker_(checker),
      config_(config),
      roadmap_(checker.space()),
      nn_(checker.space()),
      sample_root_(Rng(config.seed).fork(0)),
      query_root_(Rng(config.seed).fork(1)) {
  VOXPRM_DEMAND(sampler != nullptr, "a planner needs a sampler allocator");
  VOXPRM_DEMAND(config_.threads > 0 && config_.batch_size > 0, "planner config not validated");
  for (unsigned t = 0; t < config_.threads; ++t) {
    samplers_.push_back(sampler());
    VOXPRM_DEMAND(samplers_.back() != nullptr, "the sampler allocator returned no sampler");
  }
}

RoadmapBuilder::~RoadmapBuilder() = default;

void RoadmapBuilder::clear() {
  roadmap_.clear();
  nn_.clear();
  next_sample_ = 0;
  next_query_ = 0;
}

std::uint32_t RoadmapBuilder::addVertex(const Pose& x) {
  nn_.add(x);
  return roadmap_.addVertex(x);
}

SamplerStats RoadmapBuilder::samplerTotals() const {
  SamplerStats total;
  for (const auto& s : samplers_) total += s->stats();
  return total;
}

std::size_t RoadmapBuilder::neighborCount(std::size_t existing) const {
  if (variant_ == PrmVariant::kPrmStar) {
    const double k_star = std::numbers::e + std::numbers::e / kSe3Dimension;
    return static_cast<std::size_t>(
        std::ceil(k_star * std::log(static_cast<double>(existing) + 1)));
  }
  if (config_.neighbors > 0) return config_.neighbors;
  return variant_ == PrmVariant::kLazyPrm ? kLazyPrmNeighbors : kPrmNeighbors;
}

bool RoadmapBuilder::addBatch(const Deadline& deadline, PlanStats& stats) {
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

RoadmapBuilder::QueryOutcome RoadmapBuilder::findPath(std::uint32_t from, std::uint32_t to,
                                                      const Deadline& deadline, PlanStats& stats,
                                                      std::vector<Pose>& path) {
  for (bool first = true;; first = false) {
    if (!first && deadline.expired()) return QueryOutcome::kAborted;
    ++stats.queries;
    const auto vertices = roadmap_.shortestPath(from, to);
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
      path = std::move(smooth);
      return QueryOutcome::kFound;
    }
    ++stats.rejected_paths;
    const auto bad = invalidSegments(checker_, raw, config_.revalidate_scale, config_.threads);
    if (bad.empty()) {
      path = std::move(raw);
      return QueryOutcome::kFound;
    }
    ++stats.rejected_paths;
    for (auto s : bad) roadmap_.removeEdge((*vertices)[s], (*vertices)[s + 1]);
  }
}

}  // namespace voxprm
