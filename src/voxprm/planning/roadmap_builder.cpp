// The PRM family's construction and query steps (used by Prm and by multi-query roadmaps).
//
// Papers: Kavraki, Svestka, Latombe, Overmars, "Probabilistic roadmaps for path planning in
// high-dimensional configuration spaces", IEEE T-RA 1996 (PRM); Karaman & Frazzoli,
// "Sampling-based algorithms for optimal motion planning", IJRR 2011 (PRM*, k-nearest form with
// OMPL's constant k = e + e/d, d = 6); Bohlin & Kavraki, "Path planning using lazy PRM",
// ICRA 2000 (LazyPRM). Neighbours are nearest in the space's metric with the rotation weighted
// by the robot's size (PlannerConfig::neighbor_rotation_weight: a rotation counts as far as it
// moves the robot's surface), not OMPL's weight 1, under which a robot tens of metres across
// gets neighbours by position alone and its edges to them turn through the walls
// (docs/benchmarks.md, "Neighbours by a robot-aware metric").
// Connection: a new vertex tries its k nearest
// neighbours, either all of them whatever their component (OMPL 1.5's PRM; PRM* and LazyPRM
// always), or, by default for PRM, per component: the nearest candidate of each component first,
// the next one of that component only when the motion to the previous failed (the original PRM's
// "different components" rule, with retries). An edge inside a component adds no connectivity, and
// in open space a new vertex joins its neighbours' component with its first check: about one motion
// check per vertex instead of k. Expansion (PRM, PRM*): as OMPL's PRM::expandRoadmap, after
// every expand_every sample batches a batch of random bounce walks (Kavraki et al. 1996's
// expansion step) starts from vertices drawn with weight failed/attempted connections, so
// that poorly connected places - passage mouths - grow.
//
// Algorithm. The roadmap grows in batches of B samples. A batch (1) draws B valid samples in
// parallel, sample j of the run from its own stream sample_root.fork(j); (2) finds, in sample
// order, each new vertex's k nearest among the roadmap and the batch's earlier samples (exact:
// the kd-tree for the roadmap, a scan for the batch, merged by (distance, index)); (3) checks
// all candidate edges in parallel (PRM, PRM*) - each check is a pure function of its two poses -
// and in the same parallel pass draws the next batch's B samples (they do not depend on the
// roadmap), which step (1) of the next batch then takes as drawn; (4) commits the batch in
// sample order. A batch is atomic: when the deadline passes during (1) or its edge checks in (3)
// it is discarded and the roadmap is as before (a deadline that cuts only the drawing ahead
// leaves the batch whole, and the next batch is drawn anew). After each batch, when union-find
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
// queries (sub-linear, see nearest_neighbors.h) plus B^2/2 distances, at most B k motion
// checks (per component: about B times the number of components among the neighbours). An
// expansion batch: O(V) for the vertex weights, B walks of 5 partial motions, and the B walk
// ends connected like samples.
#include "voxprm/planning/roadmap_builder.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>

#include "voxprm/core/error.h"
#include "voxprm/core/parallel.h"
#include "voxprm/core/timer.h"
#include "voxprm/planning/path_tools.h"

namespace voxprm {

namespace {
constexpr unsigned kPrmNeighbors = 10;     // OMPL PRM's magic::DEFAULT_NEAREST_NEIGHBORS
constexpr unsigned kLazyPrmNeighbors = 5;  // OMPL LazyPRM's DEFAULT_NEAREST_NEIGHBORS_LAZY
constexpr double kSe3Dimension = 6.0;
constexpr unsigned kMaxBounceSteps = 5;  // OMPL's magic::MAX_RANDOM_BOUNCE_STEPS
// Vertices the useful-cycle test's bounded search settles at most (beyond, a member counts as
// far: the test may then add an edge a longer search would have found needless).
constexpr std::size_t kCycleSearchVertices = 4096;
}  // namespace

RoadmapBuilder::RoadmapBuilder(PrmVariant variant, const CollisionChecker& checker,
                               const StateSamplerAllocator& sampler, const PlannerConfig& config)
    : variant_(variant),
      checker_(checker),
      config_(config),
      roadmap_(checker.space()),
      nn_space_(checker.space().bounds(),
                Se3Weights{checker.space().weights().translation,
                           neighborRotationWeight(checker, config)},
                checker.space().segmentFraction()),
      nn_(nn_space_),
      sample_root_(Rng(config.seed).fork(0)),
      query_root_(Rng(config.seed).fork(1)),
      expand_root_(Rng(config.seed).fork(2)) {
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
  attempts_.clear();
  successes_.clear();
  next_sample_ = 0;
  next_batch_.reset();
  next_query_ = 0;
  next_expansion_ = 0;
  growth_batches_ = 0;
  expansions_done_ = 0;
}

std::uint32_t RoadmapBuilder::addVertex(const Pose& x) {
  nn_.add(x);
  attempts_.push_back(1);  // as OMPL, so that a vertex never tried weighs 1 in expansion
  successes_.push_back(0);
  return roadmap_.addVertex(x);
}

SamplerStats RoadmapBuilder::samplerTotals() const {
  SamplerStats total = rawSamplerTotals();
  if (next_batch_) total -= next_batch_->sampler;
  return total;
}

SamplerStats RoadmapBuilder::rawSamplerTotals() const {
  SamplerStats total;
  for (const auto& s : samplers_) total += s->stats();
  return total;
}

double RoadmapBuilder::neighborRotationWeight(const CollisionChecker& checker,
                                              const PlannerConfig& config) {
  if (config.neighbor_rotation_weight > 0) return config.neighbor_rotation_weight;
  const double w = 2 * std::sqrt(2.0 / 3.0) * checker.robotRmsRadius();
  return w > 0 ? w : checker.space().weights().rotation;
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

bool RoadmapBuilder::drawInto(DrawnBatch& b, std::size_t begin, std::size_t end, unsigned thread,
                              const Deadline& deadline, std::atomic<bool>& aborted) {
  for (std::size_t i = begin; i < end; ++i) {
    if (aborted.load(std::memory_order_relaxed) || deadline.expired()) {
      aborted = true;
      return false;
    }
    Rng rng = sample_root_.fork(b.first + i);
    b.ok[i] = samplers_[thread]->sample(rng, b.drawn[i]) ? 1 : 0;
  }
  return true;
}

bool RoadmapBuilder::addBatch(const Deadline& deadline, PlanStats& stats) {
  const std::size_t batch = config_.batch_size;
  const unsigned threads = config_.threads;
  // This batch's samples: drawn during the last batch's edge checks when that was this batch,
  // else now.
  DrawnBatch current;
  if (next_batch_ && next_batch_->first == next_sample_ && next_batch_->drawn.size() == batch) {
    current = std::move(*next_batch_);
  } else {
    current = DrawnBatch{next_sample_, std::vector<Pose>(batch), std::vector<char>(batch, 0)};
    std::atomic<bool> aborted{false};
    for (auto& s : samplers_) s->beginBatch(next_sample_);
    const SamplerStats sampler0 = rawSamplerTotals();
    Stopwatch sampling;
    parallelChunks(batch, threads, 1, [&](std::size_t b, std::size_t e, unsigned t) {
      drawInto(current, b, e, t, deadline, aborted);
    });
    stats.sampling_s += sampling.seconds();
    current.sampler = rawSamplerTotals();
    current.sampler -= sampler0;
    if (aborted) return false;
  }
  next_batch_.reset();

  std::vector<Pose> fresh;
  for (std::size_t i = 0; i < batch; ++i)
    if (current.ok[i]) fresh.push_back(current.drawn[i]);
  // PRM and PRM* draw the next batch in the edge checks' pass: one wait a batch instead of two,
  // and the threads that finish their edge groups first draw samples instead of idling. Samples
  // do not depend on the roadmap, so this changes no draw; a batch drawn before the run ends is
  // drawn in vain (its checks are counted). LazyPRM checks no edges there, so nothing overlaps.
  const bool ahead = variant_ != PrmVariant::kLazyPrm;
  DrawnBatch next{next_sample_ + batch, std::vector<Pose>(ahead ? batch : 0),
                  std::vector<char>(ahead ? batch : 0, 0)};
  if (!connectFresh(fresh, deadline, stats, ahead ? &next : nullptr)) {
    next_batch_ = std::move(current);  // whole and unused: the next call takes it as drawn
    return false;
  }
  if (next.complete) next_batch_ = std::move(next);
  next_sample_ += batch;
  ++stats.batches;
  ++growth_batches_;
  if (config_.progress != nullptr) config_.progress->add(batch);
  stats.samples_drawn += batch;
  stats.samples_failed += batch - fresh.size();
  return true;
}

std::vector<RoadmapBuilder::Candidate> RoadmapBuilder::candidateEdges(
    const std::vector<Pose>& fresh) const {
  const auto base = static_cast<std::uint32_t>(roadmap_.vertexCount());
  // Each new vertex's neighbours are a pure function of the roadmap before the batch and its
  // batch mates, so they are found in parallel (under the robot-aware weight the search is a
  // share of the run worth the threads: docs/benchmarks.md, "Neighbours by a robot-aware
  // metric") and listed in sample order.
  std::vector<std::vector<Neighbor>> nears(fresh.size());
  parallelChunks(fresh.size(), config_.threads, 4, [&](std::size_t b, std::size_t e, unsigned) {
    for (std::size_t j = b; j < e; ++j) {
      const std::size_t k = neighborCount(base + j);
      std::vector<Neighbor>& near = nears[j];
      near = nn_.nearest(fresh[j], k);
      for (std::size_t m = 0; m < j; ++m)
        near.push_back(
            {static_cast<std::uint32_t>(base + m), nn_space_.distance(fresh[j], fresh[m])});
      std::sort(near.begin(), near.end());
      if (near.size() > k) near.resize(k);
    }
  });
  std::vector<Candidate> candidates;
  for (std::size_t j = 0; j < fresh.size(); ++j)
    for (const auto& n : nears[j])
      candidates.push_back({n.index, static_cast<std::uint32_t>(base + j)});
  return candidates;
}

std::vector<std::vector<std::size_t>> RoadmapBuilder::edgeGroups(
    const std::vector<Candidate>& candidates, std::uint32_t base) {
  // Groups of candidates checked one after another: per component, the candidates of one new
  // vertex that lie in one component of the roadmap as it was before the batch (a batch mate is
  // a component of its own), nearest first; otherwise every candidate alone. A group's next
  // candidate is checked only when the motions to all its earlier ones failed. The groups
  // depend only on the roadmap and the batch, so what is checked does not depend on threads.
  std::vector<std::vector<std::size_t>> groups;
  const bool per_component =
      variant_ == PrmVariant::kPrm && config_.connection == ConnectionStrategy::kPerComponent;
  for (std::size_t i = 0; i < candidates.size();) {
    std::size_t end = i;
    while (end < candidates.size() && candidates[end].to == candidates[i].to) ++end;
    const std::size_t first_group = groups.size();
    for (std::size_t c = i; c < end; ++c) {
      const std::uint32_t from = candidates[c].from;
      std::size_t g = groups.size();
      if (per_component && from < base) {
        for (g = first_group; g < groups.size(); ++g) {
          const std::uint32_t leader = candidates[groups[g].front()].from;
          if (leader < base && roadmap_.maybeConnected(leader, from)) break;
        }
      }
      if (g == groups.size()) groups.emplace_back();
      groups[g].push_back(c);
    }
    i = end;
  }
  return groups;
}

void RoadmapBuilder::commitBatch(const std::vector<Pose>& fresh,
                                 const std::vector<Candidate>& candidates,
                                 const std::vector<std::vector<std::size_t>>& groups,
                                 const std::vector<char>& valid) {
  for (const auto& x : fresh) addVertex(x);
  const EdgeState state =
      variant_ == PrmVariant::kLazyPrm ? EdgeState::kUnchecked : EdgeState::kValid;
  for (std::size_t i = 0; i < candidates.size(); ++i)
    if (valid[i]) roadmap_.addEdge(candidates[i].from, candidates[i].to, state);
  if (variant_ == PrmVariant::kLazyPrm) return;
  // The checked candidates: each group's run up to its first valid one.
  for (const auto& group : groups)
    for (const std::size_t g : group) {
      const Candidate& c = candidates[g];
      ++attempts_[c.from];
      ++attempts_[c.to];
      if (valid[g]) {
        ++successes_[c.from];
        ++successes_[c.to];
        break;
      }
    }
}

bool RoadmapBuilder::connectFresh(const std::vector<Pose>& fresh, const Deadline& deadline,
                                  PlanStats& stats, DrawnBatch* next) {
  const unsigned threads = config_.threads;
  std::atomic<bool> aborted{false};
  Stopwatch connecting;
  const auto base = static_cast<std::uint32_t>(roadmap_.vertexCount());
  auto poseOf = [&](std::uint32_t v) -> const Pose& {
    return v >= base ? fresh[v - base] : roadmap_.pose(v);
  };
  const std::vector<Candidate> candidates = candidateEdges(fresh);
  const std::vector<std::vector<std::size_t>> groups = edgeGroups(candidates, base);

  std::vector<char> valid(candidates.size(), variant_ == PrmVariant::kLazyPrm ? 1 : 0);
  // LazyPRM checks no edge here; the others check each group in order in one thread (a group's
  // checks depend on nothing outside it), all groups in one parallel pass, and `next`'s samples
  // after them in the same pass.
  const std::size_t edge_items = variant_ == PrmVariant::kLazyPrm ? 0 : groups.size();
  const std::size_t sample_items = next != nullptr ? next->drawn.size() : 0;
  if (next != nullptr)
    for (auto& s : samplers_) s->beginBatch(next->first);
  // PRM per component: useful cycles inside a new vertex's component groups (addCycles).
  const bool cycles = variant_ == PrmVariant::kPrm &&
                      config_.connection == ConnectionStrategy::kPerComponent &&
                      config_.cycle_stretch > 0.0 && config_.cycle_checks > 0;
  if (cycle_scratch_.size() < threads) cycle_scratch_.resize(threads);
  std::vector<std::size_t> cycle_added(threads, 0);
  // Busy time per kind, to split the pass's wall time between connect_s and sampling_s.
  std::vector<double> sampling_busy(threads, 0.0), edge_busy(threads, 0.0);
  const SamplerStats sampler0 = rawSamplerTotals();
  // The drawing ahead stops on its own flag: a deadline that cuts only it leaves this batch whole.
  std::atomic<bool> next_aborted{false};
  Stopwatch pass;
  parallelChunks(
      edge_items + sample_items, threads, 1, [&](std::size_t b, std::size_t e, unsigned t) {
        for (std::size_t item = b; item < e; ++item) {
          const Stopwatch busy;
          if (item >= edge_items) {
            if (aborted.load(std::memory_order_relaxed)) return;
            const std::size_t j = item - edge_items;
            const bool done = drawInto(*next, j, j + 1, t, deadline, next_aborted);
            sampling_busy[t] += busy.seconds();
            if (!done) return;
            continue;
          }
          const std::vector<std::size_t>& group = groups[item];
          std::size_t first_valid = group.size();
          for (std::size_t i = 0; i < group.size(); ++i) {
            const std::size_t c = group[i];
            if (aborted.load(std::memory_order_relaxed) || deadline.expired()) {
              aborted = true;
              return;
            }
            valid[c] =
                checker_.checkEdge(poseOf(candidates[c].from), poseOf(candidates[c].to)) ? 1 : 0;
            if (valid[c]) {
              first_valid = i;
              break;
            }
          }
          if (cycles && first_valid + 1 < group.size() && candidates[group[0]].from < base &&
              !addCycles(group, first_valid, candidates, poseOf(candidates[group[0]].to), valid,
                         cycle_scratch_[t], cycle_added[t], deadline, aborted))
            return;
          edge_busy[t] += busy.seconds();
        }
      });
  double sampled = 0, checked = 0;
  for (unsigned t = 0; t < threads; ++t) {
    sampled += sampling_busy[t];
    checked += edge_busy[t];
  }
  const double sampling_share = sampled > 0 ? pass.seconds() * sampled / (sampled + checked) : 0.0;
  stats.sampling_s += sampling_share;
  if (next != nullptr) {  // only the sample items count in the samplers
    next->sampler = rawSamplerTotals();
    next->sampler -= sampler0;
    next->complete = !aborted && !next_aborted;
  }
  if (!aborted) {
    commitBatch(fresh, candidates, groups, valid);
    for (const std::size_t n : cycle_added) stats.cycle_edges += n;
  }
  stats.connect_s += connecting.seconds() - sampling_share;
  return !aborted;
}

bool RoadmapBuilder::addCycles(const std::vector<std::size_t>& group, std::size_t first_valid,
                               const std::vector<Candidate>& candidates, const Pose& x,
                               std::vector<char>& valid, Roadmap::LocalSearch& scratch,
                               std::size_t& added, const Deadline& deadline,
                               std::atomic<bool>& aborted) const {
  // The new vertex x joined this component through its edge to group[first_valid]; each later
  // member w (nearest first) is a candidate when the roadmap path from x to w, through x's
  // edges into the component so far, is longer than cycle_stretch x the direct motion (or
  // farther than the bounded search looks). All distances are in the roadmap before the batch
  // (edge weights: the space's metric), so what is checked depends only on that roadmap and
  // the batch, never on threads.
  const Se3Space& space = checker_.space();
  const double stretch = config_.cycle_stretch;
  std::vector<std::pair<std::uint32_t, double>> sources;
  const std::uint32_t tree = candidates[group[first_valid]].from;
  sources.emplace_back(tree, space.distance(x, roadmap_.pose(tree)));
  double radius = 0.0;
  for (std::size_t i = first_valid + 1; i < group.size(); ++i)
    radius =
        std::max(radius, stretch * space.distance(x, roadmap_.pose(candidates[group[i]].from)));
  bool searched = false;
  unsigned checks = 0;
  for (std::size_t i = first_valid + 1; i < group.size() && checks < config_.cycle_checks; ++i) {
    const std::size_t c = group[i];
    const std::uint32_t w = candidates[c].from;
    const double direct = space.distance(x, roadmap_.pose(w));
    if (!searched) {
      roadmap_.distancesWithin(sources, radius, kCycleSearchVertices, scratch);
      searched = true;
    }
    const auto it = scratch.settled.find(w);
    if (it != scratch.settled.end() && it->second <= stretch * direct) continue;
    if (aborted.load(std::memory_order_relaxed) || deadline.expired()) {
      aborted = true;
      return false;
    }
    ++checks;
    if (!checker_.checkEdge(roadmap_.pose(w), x)) continue;
    valid[c] = 1;
    ++added;
    sources.emplace_back(w, direct);
    searched = false;
  }
  return true;
}

bool RoadmapBuilder::grow(const Deadline& deadline, PlanStats& stats) {
  // One expansion after each completed block of expand_every sample batches.
  const bool expand = config_.expand_every > 0 && variant_ != PrmVariant::kLazyPrm &&
                      expansions_done_ < growth_batches_ / config_.expand_every;
  if (!expand) return addBatch(deadline, stats);
  ++expansions_done_;
  return expandBatch(deadline, stats);
}

bool RoadmapBuilder::expandBatch(const Deadline& deadline, PlanStats& stats) {
  const std::size_t walks = config_.batch_size;
  const std::size_t n = roadmap_.vertexCount();
  if (n == 0) return true;
  // OMPL's PDF: vertex v with weight (attempts - successes) / attempts.
  std::vector<double> prefix(n);
  double total = 0.0;
  for (std::size_t v = 0; v < n; ++v) {
    total += static_cast<double>(attempts_[v] - successes_[v]) / attempts_[v];
    prefix[v] = total;
  }
  if (total <= 0.0) return true;
  std::vector<std::uint32_t> from(walks);
  std::vector<Rng> rngs;
  rngs.reserve(walks);
  for (std::size_t i = 0; i < walks; ++i) {
    rngs.push_back(expand_root_.fork(next_expansion_ + i));
    const double u = rngs.back().uniform01() * total;
    const auto it = std::upper_bound(prefix.begin(), prefix.end(), u);
    from[i] = static_cast<std::uint32_t>(std::min<std::size_t>(it - prefix.begin(), n - 1));
  }

  // Random bounce walks (OMPL's SpaceInformation::randomBounceMotion): from the vertex, move
  // toward a uniform pose as far as the motion stays valid, kMaxBounceSteps times. The stop
  // before the first invalid state is re-checked as a motion of its own, so every edge of the
  // chain is a checked motion.
  std::vector<std::vector<Pose>> chains(walks);
  std::atomic<bool> aborted{false};
  const Se3Space& space = checker_.space();
  Stopwatch walking;
  parallelChunks(walks, config_.threads, 1, [&](std::size_t b, std::size_t e, unsigned) {
    for (std::size_t i = b; i < e; ++i) {
      Pose prev = roadmap_.pose(from[i]);
      for (unsigned step = 0; step < kMaxBounceSteps; ++step) {
        if (aborted.load(std::memory_order_relaxed) || deadline.expired()) {
          aborted = true;
          return;
        }
        const Pose target{rngs[i].inBox(space.bounds()), rngs[i].rotation()};
        const double t = checker_.firstInvalidFraction(prev, target);
        if (t <= 0.0) continue;
        const Pose stop = t >= 1.0 ? target : space.interpolate(prev, target, t);
        if (t < 1.0 && !checker_.checkMotion(prev, stop)) continue;
        chains[i].push_back(stop);
        prev = stop;
      }
    }
  });
  stats.sampling_s += walking.seconds();
  if (aborted) return false;

  // The walk's last pose joins as a milestone (connected like a sample); the poses before it
  // chain the walk's start vertex to it.
  std::vector<Pose> lasts;
  for (const auto& c : chains)
    if (!c.empty()) lasts.push_back(c.back());
  const auto first_last = static_cast<std::uint32_t>(roadmap_.vertexCount());
  if (!connectFresh(lasts, deadline, stats)) return false;
  std::uint32_t milestone = first_last;
  for (std::size_t i = 0; i < walks; ++i) {
    if (chains[i].empty()) continue;
    std::uint32_t prev = from[i];
    for (std::size_t s = 0; s + 1 < chains[i].size(); ++s) {
      const std::uint32_t m = addVertex(chains[i][s]);
      attempts_[m] = 1;
      roadmap_.addEdge(prev, m, EdgeState::kValid);
      prev = m;
    }
    roadmap_.addEdge(prev, milestone++, EdgeState::kValid);
  }
  next_expansion_ += walks;
  ++stats.expansions;
  return true;
}

RoadmapBuilder::QueryOutcome RoadmapBuilder::findPath(std::uint32_t from, std::uint32_t to,
                                                      const Deadline& deadline, PlanStats& stats,
                                                      std::vector<Pose>& path) {
  for (bool first = true;; first = false) {
    if (!first && deadline.expired()) return QueryOutcome::kAborted;
    ++stats.queries;
    const Stopwatch searching;
    const auto vertices = roadmap_.shortestPath(from, to);
    stats.graph_search_s += searching.seconds();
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
      parallelChunks(unchecked.size(), config_.threads, 1,
                     [&](std::size_t b, std::size_t e, unsigned) {
                       for (std::size_t i = b; i < e; ++i) {
                         const std::size_t s = unchecked[i];
                         valid[i] = checker_.checkEdge(roadmap_.pose((*vertices)[s]),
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
      stats.roadmap_path_length = pathLength(checker_.space(), raw);
      simplifyFound(checker_, config_, smooth, rng, stats);
      path = std::move(smooth);
      return QueryOutcome::kFound;
    }
    ++stats.rejected_paths;
    const auto bad = invalidSegments(checker_, raw, config_.revalidate_scale, config_.threads);
    if (bad.empty()) {
      stats.roadmap_path_length = pathLength(checker_.space(), raw);
      path = std::move(raw);
      return QueryOutcome::kFound;
    }
    ++stats.rejected_paths;
    for (auto s : bad) roadmap_.removeEdge((*vertices)[s], (*vertices)[s + 1]);
  }
}

}  // namespace voxprm
