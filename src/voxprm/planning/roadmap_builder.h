#pragma once
// The roadmap construction and query steps of the PRM family, shared by Prm (one start/goal
// query) and multi-query roadmaps (built once, saved, queried many times).
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "voxprm/planning/nearest_neighbors.h"
#include "voxprm/planning/planner.h"
#include "voxprm/planning/roadmap.h"

namespace voxprm {

enum class PrmVariant {
  kPrm,      ///< k nearest (default 10), every edge checked when added (OMPL's PRM)
  kPrmStar,  ///< k = ceil(e (1 + 1/6) log(n + 1)) nearest, as OMPL's PRM* (KStarStrategy)
  kLazyPrm,  ///< k nearest (default 5), edges checked only when on a candidate path
};

/// Grows a roadmap in deterministic batches and answers queries on it. See roadmap_builder.cpp
/// for the algorithm and what is deterministic. The checker must outlive the builder.
class RoadmapBuilder {
 public:
  /// @pre sampler != nullptr, config validated (makePlanner's checks)
  RoadmapBuilder(PrmVariant variant, const CollisionChecker& checker,
                 const StateSamplerAllocator& sampler, const PlannerConfig& config);
  ~RoadmapBuilder();
  RoadmapBuilder(const RoadmapBuilder&) = delete;
  RoadmapBuilder& operator=(const RoadmapBuilder&) = delete;

  /// Draws one batch of config.batch_size samples and connects them. Returns false, leaving the
  /// roadmap as it was, when the deadline passes during the batch.
  [[nodiscard]] bool addBatch(const Deadline& deadline, PlanStats& stats);

  /// One growth step: a sample batch (addBatch), or, after every config.expand_every sample
  /// batches, an expansion batch (expandBatch; PRM and PRM* only). False as addBatch.
  [[nodiscard]] bool grow(const Deadline& deadline, PlanStats& stats);

  /// OMPL PRM's roadmap expansion, batched: config.batch_size random bounce walks, each from a
  /// vertex drawn with weight (failed / attempted connections), its stops added as a chain of
  /// vertices and its last stop connected like a sample. False, leaving the roadmap as it was,
  /// when the deadline passes.
  [[nodiscard]] bool expandBatch(const Deadline& deadline, PlanStats& stats);

  /// Adds a vertex to the roadmap and the neighbour index, without edges.
  std::uint32_t addVertex(const Pose& x);

  enum class QueryOutcome { kFound, kDisconnected, kAborted };
  /// A* from `from` to `to`; LazyPRM edges on the path are checked (invalid ones removed, A*
  /// repeats); the path is shortcut and re-validated at the fine resolution; a path that fails
  /// loses its failing edges and A* repeats. On kFound `path` holds the validated path.
  /// kDisconnected: no path on the graph (components are rebuilt, exact again).
  [[nodiscard]] QueryOutcome findPath(std::uint32_t from, std::uint32_t to,
                                      const Deadline& deadline, PlanStats& stats,
                                      std::vector<Pose>& path);

  /// k for a new vertex when `existing` vertices are in the roadmap.
  [[nodiscard]] std::size_t neighborCount(std::size_t existing) const;
  [[nodiscard]] PrmVariant variant() const { return variant_; }
  [[nodiscard]] const CollisionChecker& checker() const { return checker_; }
  [[nodiscard]] const PlannerConfig& config() const { return config_; }

  [[nodiscard]] Roadmap& roadmap() { return roadmap_; }
  [[nodiscard]] const Roadmap& roadmap() const { return roadmap_; }
  [[nodiscard]] const Se3NearestNeighbors& neighbors() const { return nn_; }
  /// The metric of neighbors(): the space's, with config.neighbor_rotation_weight.
  [[nodiscard]] const Se3Space& neighborSpace() const { return nn_space_; }
  /// The rotation weight config.neighbor_rotation_weight asks for (0: the robot's; the space's
  /// own weight when the robot has no surface).
  [[nodiscard]] static double neighborRotationWeight(const CollisionChecker& checker,
                                                     const PlannerConfig& config);
  /// The samplers' counters summed over threads: the batches drawn so far and draws a deadline
  /// cut short, not a whole batch held for the next call (drawn ahead during the last edge
  /// checks, or drawn for a batch the deadline then stopped).
  [[nodiscard]] SamplerStats samplerTotals() const;

  /// Samples drawn so far (whole batches): sample j of the run comes from its own stream, so a
  /// roadmap restored with setSamplesDrawn(n) grows on exactly as the original would have.
  [[nodiscard]] std::uint64_t samplesDrawn() const { return next_sample_; }
  void setSamplesDrawn(std::uint64_t n) {
    next_sample_ = n;
    if (next_batch_ && next_batch_->first != n) next_batch_.reset();
  }
  /// Queries answered so far (each takes its own shortcut stream).
  [[nodiscard]] std::uint64_t queriesRun() const { return next_query_; }
  void setQueriesRun(std::uint64_t n) { next_query_ = n; }

  /// Empties the roadmap and restarts the random streams.
  void clear();

 private:
  SamplerStats rawSamplerTotals() const;
  /// A batch of samples: sample `first` + j of the run in drawn[j], ok[j] when it was valid.
  struct DrawnBatch {
    std::uint64_t first{0};
    std::vector<Pose> drawn;
    std::vector<char> ok;
    SamplerStats sampler{};  ///< the samplers' counts for drawing it
    bool complete{false};    ///< drawn ahead whole (connectFresh sets it)
  };
  /// Draws sample `b.first` + j into b for j in [begin, end) with sampler `thread`; false when
  /// the deadline passed (or `aborted` was set) first.
  bool drawInto(DrawnBatch& b, std::size_t begin, std::size_t end, unsigned thread,
                const Deadline& deadline, std::atomic<bool>& aborted);
  /// Adds `fresh` as vertices with their k-nearest edges (checked per the strategy); false,
  /// adding nothing, when the deadline passes. With `next`, its samples are drawn in the same
  /// parallel pass as the edge checks (after them in the queue), and next->complete says whether
  /// all were (a deadline during them alone still adds `fresh`).
  [[nodiscard]] bool connectFresh(const std::vector<Pose>& fresh, const Deadline& deadline,
                                  PlanStats& stats, DrawnBatch* next = nullptr);
  /// A possible edge: from a neighbour to a new vertex (the batch's vertices are numbered from
  /// the roadmap's vertex count on, in sample order).
  struct Candidate {
    std::uint32_t from, to;
  };
  /// Each new vertex's k nearest among the roadmap and its batch mates before it, in sample
  /// order and nearest first (found in parallel: a pure function of the roadmap and the batch).
  [[nodiscard]] std::vector<Candidate> candidateEdges(const std::vector<Pose>& fresh) const;
  /// The candidates (indices) in groups checked one after another; see connectFresh.
  [[nodiscard]] std::vector<std::vector<std::size_t>> edgeGroups(
      const std::vector<Candidate>& candidates, std::uint32_t base);
  /// Adds `fresh` and the valid candidates' edges, and counts the attempts: each group's run of
  /// checked candidates up to its first valid one.
  void commitBatch(const std::vector<Pose>& fresh, const std::vector<Candidate>& candidates,
                   const std::vector<std::vector<std::size_t>>& groups,
                   const std::vector<char>& valid);

  /// The useful-cycle test (PlannerConfig::cycle_stretch) on one per-component group whose
  /// member first_valid joined the new vertex x: checks later members whose roadmap path from
  /// x is too long, at most config.cycle_checks, setting valid[] for those joined. False when
  /// the deadline passed (or `aborted` was set). Const: the roadmap is only read.
  [[nodiscard]] bool addCycles(const std::vector<std::size_t>& group, std::size_t first_valid,
                               const std::vector<Candidate>& candidates, const Pose& x,
                               std::vector<char>& valid, Roadmap::LocalSearch& scratch,
                               std::size_t& added, const Deadline& deadline,
                               std::atomic<bool>& aborted) const;

  PrmVariant variant_;
  const CollisionChecker& checker_;
  PlannerConfig config_;
  std::vector<std::unique_ptr<StateSampler>> samplers_;  // one per thread
  Roadmap roadmap_;
  Se3Space nn_space_;  // before nn_, which copies it
  Se3NearestNeighbors nn_;
  Rng sample_root_;
  Rng query_root_;
  Rng expand_root_;
  std::vector<std::uint32_t> attempts_, successes_;  // connection attempts per vertex
  std::vector<Roadmap::LocalSearch> cycle_scratch_;  // one per thread
  // A whole batch of samples not yet added: the next one, drawn while the last batch's edges
  // were checked, or one a deadline stopped before its edges were. Used when its first sample is
  // next_sample_.
  std::optional<DrawnBatch> next_batch_;
  std::uint64_t next_sample_{0};
  std::uint64_t next_query_{0};
  std::uint64_t next_expansion_{0};
  std::uint64_t growth_batches_{0};
  std::uint64_t expansions_done_{0};
};

}  // namespace voxprm
