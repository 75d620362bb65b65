// A portfolio planner: voxprm's PRM and RRT-Connect take turns on one query, each with its own
// sampler from the same prepared one (one voxel map), until one of them returns a path.
//
// Why. Neither planner is the faster on every problem, and which one a problem favours is not
// known before planning (docs/benchmarks.md, "voxprm's planners against OMPL's best"). Running
// both in turns bounds the loss: with equal shares, the query costs at most about twice the
// time of the member that needs less (an algorithm portfolio: Huberman, Lukose and Hogg, "An
// economics approach to hard computational problems", Science 1997; Gomes and Selman,
// "Algorithm portfolios", AIJ 2001). docs/design.md, "Two planners in turns", has the design.
//
// Method. A turn is one batch of the member whose work so far is smaller, RRT-Connect on a tie
// (so it has the first turn: its batch is the cheaper one, and it solves an easy query before
// the PRM has drawn a sample): for the PRM, config's batch size of samples, connected, then the
// query (Prm::solve with a budget of one batch); for RRT-Connect, batch size iterations
// (RrtConnect::solve likewise). Work is the turn's estimated cost, from the shared checker's
// counters over the turn (work()): FCL calls plus a tenth of the state checks (a state the
// distance-field certificate settles costs a small fraction of an FCL call), times 1.6 for
// RRT-Connect, whose nearest-neighbour query per step and targets cost time the checks do not
// count (the weight is the median of its measured time per unit against the PRM's,
// docs/benchmarks.md, "Two planners in turns"). So equal work is about equal time at one
// thread; with T threads the PRM's batches run on T threads and RRT-Connect's iterations on
// one. Work, not the clock, is the unit, so that the turns, and so the path, depend neither on
// the thread count nor on the machine's load. Each member keeps its own state between turns
// (roadmap, trees, streams), exactly as across two calls of its own solve(). RRT-Connect's seed
// is drawn from the configured one (Rng(seed).fork(2)), so that its streams are not the PRM's.
//
// Correctness. Every path returned is a member's returned path, so it has that member's
// guarantees: valid at the motion resolution and re-validated at the fine scale
// (revalidate_scale) before it is returned (prm.cpp, rrt_connect.cpp). Each turn goes to the
// member with less work, so neither falls behind the other by more than one turn, and every
// turn does work (a batch draws and checks samples, an iteration checks a target or a step).
// Both members are probabilistically complete (PRM: Kavraki et al. 1996; RRT-Connect: Kuffner
// and LaValle 2000), and each runs as it would alone, so the portfolio is too.
//
// Determinism. A turn's work is that of one whole batch, a function of the seed and the
// settings (each member's batches are deterministic), so the order of the turns, and with it
// the path and the counters (not the times), depends only on the seed and the settings. The
// clock decides only where a timed-out run stops.
//
// Cost: the members' own, plus one comparison per turn; the voxel map is prepared once by the
// caller and shared. Memory: both members' (the roadmap, and two trees).
#include "voxprm/planning/portfolio.h"

#include <algorithm>

#include "voxprm/core/error.h"
#include "voxprm/core/rng.h"
#include "voxprm/core/timer.h"

namespace voxprm {

namespace {

// The additive fields of one turn into the total; the sizes and the path's are set at the end.
void addTurn(PlanStats& total, const PlanStats& turn) {
  total.checks += turn.checks;
  total.batches += turn.batches;
  total.expansions += turn.expansions;
  total.samples_drawn += turn.samples_drawn;
  total.samples_failed += turn.samples_failed;
  total.sampler += turn.sampler;
  total.cycle_edges += turn.cycle_edges;
  total.queries += turn.queries;
  total.rejected_paths += turn.rejected_paths;
  total.sampling_s += turn.sampling_s;
  total.connect_s += turn.connect_s;
  total.query_s += turn.query_s;
  total.graph_search_s += turn.graph_search_s;
  total.simplify_s += turn.simplify_s;
}

}  // namespace

Portfolio::Portfolio(PlanningContext context, const PlannerConfig& config)
    : preprocess_s_(context.preprocess_s),
      prm_(PrmVariant::kPrm, context, config),
      rrt_(std::move(context), rrtConfig(config)) {}

Portfolio::~Portfolio() = default;

PlannerConfig Portfolio::rrtConfig(PlannerConfig config) {
  config.seed = Rng(config.seed).fork(2).next();
  return config;
}

double Portfolio::work(int member, const CheckCounters& c) {
  const double units = static_cast<double>(c.fcl_calls) + 0.1 * static_cast<double>(c.state_checks);
  return member == 1 ? 1.6 * units : units;
}

void Portfolio::clear() {
  prm_.clear();
  rrt_.clear();
  work_ = {};
  last_work_ = {};
  last_ = {};
  solved_by_.reset();
  solution_.clear();
}

PlanResult Portfolio::solve(const Deadline& deadline) {
  Stopwatch watch;
  PlanResult result;
  result.stats.preprocess_s = preprocess_s_;
  auto finish = [&](PlanStatus status) {
    result.status = status;
    PlanStats& s = result.stats;
    s.roadmap_vertices = last_[0].roadmap_vertices + last_[1].roadmap_vertices;
    s.roadmap_edges = last_[0].roadmap_edges + last_[1].roadmap_edges;
    s.solve_s = watch.seconds();
    return std::move(result);
  };
  // The winner's path, with the path's stats of its winning (and last) turn.
  auto solved = [&] {
    const PlanStats& won = last_[*solved_by_];
    result.path = solution_;
    result.stats.path_states = solution_.size();
    result.stats.path_length = won.path_length;
    result.stats.roadmap_path_length = won.roadmap_path_length;
    return finish(PlanStatus::kSolved);
  };
  if (solved_by_) return solved();  // solved before: the members hold it still
  do {
    const int m = work_[1] <= work_[0] ? 1 : 0;
    PlanResult turn = m == 0 ? prm_.solve(deadline, 1) : rrt_.solve(deadline, 1);
    addTurn(result.stats, turn.stats);
    // At least 1, so that a checker that counts nothing still gives both members turns.
    last_work_[m] = std::max(1.0, work(m, turn.stats.checks));
    work_[m] += last_work_[m];
    last_[m] = turn.stats;
    if (turn.status == PlanStatus::kInvalidStart || turn.status == PlanStatus::kInvalidGoal) {
      result.message = std::move(turn.message);
      return finish(turn.status);
    }
    if (turn.solved()) {
      solved_by_ = m;
      solution_ = std::move(turn.path);
      return solved();
    }
  } while (!deadline.expired());
  return finish(PlanStatus::kTimeout);
}

}  // namespace voxprm
