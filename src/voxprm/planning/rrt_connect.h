#pragma once
// RRT-Connect (Kuffner & LaValle 2000) whose random targets come from the planner's sampler
// (with `voxel`, the voxel-guided draws: medial and passage candidates, bridge tests), a second
// planner beside the PRM family for the single-query puzzles a roadmap connects slowly.
// See rrt_connect.cpp for the method, why it is correct and its cost.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "voxprm/planning/nearest_neighbors.h"
#include "voxprm/planning/planner.h"

namespace voxprm {

/// A balanced bidirectional RRT (RRT-Connect) over the context's checker and sampler.
class RrtConnect final : public Planner {
 public:
  /// @pre context.checker != nullptr, context.sampler set, config validated (makePlanner)
  RrtConnect(PlanningContext context, const PlannerConfig& config);
  ~RrtConnect() override;

  [[nodiscard]] PlanResult solve(const Deadline& deadline) override;
  /// As solve(), but returns (kTimeout) after at most `max_batches` x config's batch size
  /// iterations: a deterministic share of the work (Portfolio).
  [[nodiscard]] PlanResult solve(const Deadline& deadline, std::uint64_t max_batches);
  void clear() override;
  [[nodiscard]] std::string_view name() const override { return "rrtconnect"; }

  /// A tree: vertex 0 is its root (the start or the goal); parent[v] < v.
  struct Tree {
    std::vector<Pose> poses;
    std::vector<std::uint32_t> parent;
    std::vector<char> dead;  ///< cut off after one of its edges failed the fine re-check
    std::unique_ptr<Se3NearestNeighbors> nn;
  };
  /// The start tree (0) and the goal tree (1).
  [[nodiscard]] const Tree& tree(int i) const { return trees_[i]; }

 private:
  enum class Extend { kTrapped, kAdvanced, kReached };
  /// One step of tree t toward `target` (at most config's step): the nearest live vertex, the
  /// straight motion up to the step, cut at the last valid state before its first invalid one.
  Extend extend(int t, const Pose& target);
  [[nodiscard]] std::uint32_t nearestLive(const Tree& tree, const Pose& x) const;
  std::uint32_t addVertex(Tree& tree, const Pose& x, std::uint32_t parent);
  /// The path through the vertex `a` of tree 0 and `b` of tree 1 (equal poses), shortcut and
  /// re-validated; false after cutting the trees at the edges that failed the fine check.
  bool finishPath(std::uint32_t a, std::uint32_t b, PlanStats& stats, std::vector<Pose>& path);
  void cutSubtree(Tree& tree, std::uint32_t v);

  PlanningContext context_;
  PlannerConfig config_;
  const CollisionChecker& checker_;
  Se3Space nn_space_;
  std::unique_ptr<StateSampler> sampler_;
  Tree trees_[2];
  Rng target_root_;
  Rng query_root_;
  std::uint64_t iterations_{0};
  std::uint64_t queries_{0};
  std::uint32_t last_added_{0};  // the vertex the last extend added (kAdvanced, kReached)
  bool started_{false};
  std::optional<std::vector<Pose>> solution_;
};

}  // namespace voxprm
