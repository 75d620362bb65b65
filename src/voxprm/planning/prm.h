#pragma once
// PRM (Kavraki, Svestka, Latombe, Overmars 1996), PRM* (Karaman & Frazzoli 2011, k-nearest
// form) and LazyPRM (Bohlin & Kavraki 2000) over one batched, deterministic roadmap builder.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "voxprm/planning/planner.h"
#include "voxprm/planning/roadmap_builder.h"

namespace voxprm {

/// The roadmap planners. See roadmap_builder.cpp for the algorithm and what is deterministic.
class Prm final : public Planner {
 public:
  /// @pre context.checker != nullptr, context.sampler set, config validated (makePlanner)
  Prm(PrmVariant variant, PlanningContext context, const PlannerConfig& config);
  ~Prm() override;

  [[nodiscard]] PlanResult solve(const Deadline& deadline) override;
  /// As solve(), but returns (kTimeout) after adding at most `max_batches` sample batches and
  /// running the query after each: a deterministic share of the work (Portfolio).
  [[nodiscard]] PlanResult solve(const Deadline& deadline, std::uint64_t max_batches);
  void clear() override;
  [[nodiscard]] std::string_view name() const override;

  /// The roadmap as it stands (start is vertex 0, goal vertex 1, once solve() ran).
  [[nodiscard]] const Roadmap& roadmap() const { return builder_.roadmap(); }

 private:
  void connectStartGoal();

  PlanningContext context_;
  RoadmapBuilder builder_;
  bool started_{false};
};

}  // namespace voxprm
