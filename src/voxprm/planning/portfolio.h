#pragma once
// A portfolio of two planners, PRM and RRT-Connect, taking turns on one query (portfolio.cpp).
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "voxprm/planning/planner.h"
#include "voxprm/planning/prm.h"
#include "voxprm/planning/rrt_connect.h"

namespace voxprm {

class Portfolio final : public Planner {
 public:
  /// @pre context.checker != nullptr, context.sampler set, config validated (makePlanner)
  Portfolio(PlanningContext context, const PlannerConfig& config);
  ~Portfolio() override;

  [[nodiscard]] PlanResult solve(const Deadline& deadline) override;
  void clear() override;
  [[nodiscard]] std::string_view name() const override { return "portfolio"; }

  /// The estimated cost of a turn of `member` (0 the PRM, 1 RRT-Connect) that made the checks
  /// `c`: FCL calls plus a tenth of the state checks, times 1.6 for RRT-Connect (portfolio.cpp).
  [[nodiscard]] static double work(int member, const CheckCounters& c);
  /// Work spent so far by the PRM (0) and by RRT-Connect (1), and in the member's last turn.
  /// Each turn goes to the member with less work, so after any solve() each member's work
  /// before its last turn is at most the other's: workOf(m) - lastTurnWork(m) <= workOf(1 - m).
  [[nodiscard]] double workOf(int member) const { return work_[member]; }
  [[nodiscard]] double lastTurnWork(int member) const { return last_work_[member]; }
  /// The configuration RRT-Connect runs with: `config` with the seed Rng(seed).fork(2).next().
  [[nodiscard]] static PlannerConfig rrtConfig(PlannerConfig config);
  /// 0 when the PRM found the returned path, 1 when RRT-Connect did; empty before.
  [[nodiscard]] std::optional<int> solvedBy() const { return solved_by_; }
  [[nodiscard]] const Prm& prm() const { return prm_; }
  [[nodiscard]] const RrtConnect& rrtConnect() const { return rrt_; }

 private:
  double preprocess_s_;  // the caller's, reported in every result
  Prm prm_;
  RrtConnect rrt_;
  std::array<double, 2> work_{};
  std::array<double, 2> last_work_{};
  std::array<PlanStats, 2> last_{};  // each member's stats of its last turn (its sizes)
  std::optional<int> solved_by_;     // set with solution_, the path that member returned
  std::vector<Pose> solution_;
};

}  // namespace voxprm
