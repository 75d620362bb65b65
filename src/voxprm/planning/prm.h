#pragma once
// PRM (Kavraki, Svestka, Latombe, Overmars 1996), PRM* (Karaman & Frazzoli 2011, k-nearest
// form) and LazyPRM (Bohlin & Kavraki 2000) over one batched, deterministic roadmap builder.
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

/// The roadmap planners. See prm.cpp for the algorithm and what is deterministic.
class Prm final : public Planner {
 public:
  /// @pre context.checker != nullptr, context.sampler set, config validated (makePlanner)
  Prm(PrmVariant variant, PlanningContext context, const PlannerConfig& config);
  ~Prm() override;

  [[nodiscard]] PlanResult solve(const Deadline& deadline) override;
  void clear() override;
  [[nodiscard]] std::string_view name() const override;

  /// The roadmap as it stands (start is vertex 0, goal vertex 1, once solve() ran).
  [[nodiscard]] const Roadmap& roadmap() const { return roadmap_; }

 private:
  enum class QueryOutcome { kFound, kDisconnected, kAborted };
  [[nodiscard]] std::size_t neighborCount(std::size_t existing) const;
  [[nodiscard]] bool addBatch(const Deadline& deadline, PlanStats& stats);
  [[nodiscard]] QueryOutcome query(const Deadline& deadline, PlanResult& result);
  void connectStartGoal();

  PrmVariant variant_;
  PlanningContext context_;
  PlannerConfig config_;
  const CollisionChecker& checker_;
  std::vector<std::unique_ptr<StateSampler>> samplers_;  // one per thread
  Roadmap roadmap_;
  Se3NearestNeighbors nn_;
  Rng sample_root_;
  Rng query_root_;
  std::uint64_t next_sample_{0};
  std::uint64_t next_query_{0};
  bool started_{false};
};

}  // namespace voxprm
