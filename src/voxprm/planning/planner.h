#pragma once
// The planner plug point (OMPL's Planner: solve under a time limit, clear) and the result every
// planner reports. Normal outcomes (time out, invalid start or goal) are statuses.
#include <cmath>
#include <concepts>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "voxprm/collision/check_counters.h"
#include "voxprm/collision/collision_checker.h"
#include "voxprm/core/progress.h"
#include "voxprm/core/timer.h"
#include "voxprm/sampling/state_sampler.h"

namespace voxprm {

enum class PlanStatus { kSolved, kTimeout, kInvalidStart, kInvalidGoal };

/// "solved", "timeout", "invalid start", "invalid goal".
[[nodiscard]] std::string_view toString(PlanStatus status);

/// What one solve() call did. Counters are deltas over the call.
struct PlanStats {
  /// The checker's counters over the call (CheckCounters::forEachField names them).
  CheckCounters checks;
  std::size_t roadmap_vertices{0};  ///< at the end of the call (start and goal included)
  std::size_t roadmap_edges{0};
  std::size_t batches{0};           ///< whole sample batches added in this call
  std::size_t expansions{0};        ///< whole expansion batches added in this call
  std::uint64_t samples_drawn{0};   ///< sampler calls
  std::uint64_t samples_failed{0};  ///< sampler calls that found no valid pose
  /// The samplers' own counters, summed over threads (includes samples of discarded batches).
  SamplerStats sampler;
  std::size_t cycle_edges{0};     ///< edges added by the useful-cycle test (cycle_stretch)
  std::size_t queries{0};         ///< A* searches on the roadmap
  std::size_t rejected_paths{0};  ///< candidate paths that failed the fine re-validation
  double preprocess_s{0.0};       ///< as handed in by the caller (sampler preparation)
  /// Wall time drawing samples, and (connect_s) finding neighbours and checking edges; the pass
  /// that checks a batch's edges and draws the next batch is split between them by busy time.
  double sampling_s{0.0};
  double connect_s{0.0};
  double query_s{0.0};         ///< wall time in A*, lazy edge checks, shortcutting, re-validation
  double graph_search_s{0.0};  ///< of query_s, wall time in the graph searches (A*) alone
  /// Of query_s, wall time in simplifyPath and its re-check (simplify_rounds > 0): reported as
  /// OMPL's path simplification is, beside the time to the first (shortcut) path.
  double simplify_s{0.0};
  double solve_s{0.0};      ///< wall time of the whole call
  double path_length{0.0};  ///< sum of Se3Space distances along the path (0 when unsolved)
  std::size_t path_states{0};
  /// Length of the roadmap path the returned path was shortcut from (0 when unsolved): the
  /// graph's detour before smoothing, against the straight line.
  double roadmap_path_length{0.0};

  /// Applies `f(name, value)` to every field but `checks`, in a fixed order: the one table that
  /// output writers (JSON, CSV, Python) iterate together with CheckCounters::forEachField, so
  /// that each quantity has one name everywhere. `value` is a (const) reference to the field;
  /// times end in "_s" and are in seconds.
  template <class Stats, class F>
  requires std::same_as<std::remove_const_t<Stats>, PlanStats>
  static constexpr void forEachField(Stats& s, F&& f) {
    f("roadmap_vertices", s.roadmap_vertices);
    f("roadmap_edges", s.roadmap_edges);
    f("batches", s.batches);
    f("expansions", s.expansions);
    f("samples", s.samples_drawn);
    f("samples_failed", s.samples_failed);
    f("sampler_calls", s.sampler.calls);
    f("sampler_successes", s.sampler.successes);
    f("sampler_attempts", s.sampler.attempts);
    f("sampler_validity_checks", s.sampler.validity_checks);
    f("cycle_edges", s.cycle_edges);
    f("queries", s.queries);
    f("rejected_paths", s.rejected_paths);
    f("preprocess_s", s.preprocess_s);
    f("sampling_s", s.sampling_s);
    f("connect_s", s.connect_s);
    f("query_s", s.query_s);
    f("graph_search_s", s.graph_search_s);
    f("simplify_s", s.simplify_s);
    f("solve_s", s.solve_s);
    f("path_length", s.path_length);
    f("path_states", s.path_states);
    f("roadmap_path_length", s.roadmap_path_length);
  }
};

struct PlanResult {
  PlanStatus status{PlanStatus::kTimeout};
  /// For an invalid start/goal: "start pose is invalid: out of bounds" or
  /// "goal pose is invalid: in contact with the world"; empty otherwise.
  std::string message;
  /// From start to goal; each segment passed checkMotion at the configured fine resolution.
  std::vector<Pose> path;
  PlanStats stats;

  [[nodiscard]] bool solved() const { return status == PlanStatus::kSolved; }
};

/// A motion planner for one start/goal query on one checker.
class Planner {
 public:
  virtual ~Planner() = default;
  Planner() = default;
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// Grows the current roadmap until solved or the deadline passes; a second call continues
  /// from the roadmap the first one left. Returns at once (kTimeout) when the deadline has
  /// already passed, after the start/goal validity check.
  [[nodiscard]] virtual PlanResult solve(const Deadline& deadline) = 0;
  /// Forgets the roadmap and restarts the random streams: the next solve() repeats the first.
  virtual void clear() = 0;
  [[nodiscard]] virtual std::string_view name() const = 0;
};

/// What a planner works on. The checker must outlive the planner.
struct PlanningContext {
  const CollisionChecker* checker{nullptr};
  Pose start;
  Pose goal;
  StateSamplerAllocator sampler;
  double preprocess_s{0.0};  ///< reported in PlanStats (time the caller spent on the sampler)
};

/// Which of a new vertex's k nearest neighbours PRM tries to connect to.
enum class ConnectionStrategy {
  /// Every one of the k, whatever its component (OMPL 1.5's PRM).
  kAllNearest,
  /// The nearest of each component among the k, the next one of a component only when the
  /// motion to the previous failed (Kavraki et al.'s original strategy, with retries): an edge
  /// inside a component adds no connectivity, so open space costs about one motion check per
  /// vertex instead of k. PRM only; PRM* and LazyPRM always use all k.
  kPerComponent,
};

/// Planner options (defaults as OMPL where OMPL has one).
struct PlannerConfig {
  unsigned threads{2};  ///< sampling and edge-check threads, 1..maxThreads() (core/checks.h)
  std::uint64_t seed{1};
  unsigned neighbors{0};  ///< k; 0 = the planner's default (PRM 10, LazyPRM 5, as OMPL)
  /// Weight of the rotation distance in the metric that picks a new vertex's k nearest (and a
  /// query pose's); the translation weight stays the space's. 0 = the robot's: 2 sqrt(2/3) x
  /// CollisionChecker::robotRmsRadius, so that a rotation counts as far as it moves the robot's
  /// surface in root mean square (OMPL's rotation distance is half the angle). 1 = OMPL's SE3
  /// metric, which on a robot tens of metres across picks neighbours by position alone.
  /// Edge costs, path lengths and the motion resolution keep the space's metric either way.
  /// @pre >= 0 and finite
  double neighbor_rotation_weight{0.0};
  ConnectionStrategy connection{ConnectionStrategy::kPerComponent};
  /// PRM/PRM*: one roadmap-expansion batch (random bounce walks from poorly connected
  /// vertices, as OMPL's PRM::expandRoadmap) after every `expand_every` sample batches;
  /// 0 = never (the default: at about OMPL's share it cost time and solved no run more on the
  /// bundled problems; docs/benchmarks.md, "Roadmap expansion (OMPL's expandRoadmap), measured
  /// and left off").
  unsigned expand_every{0};
  /// PRM with per-component connection: also join a new vertex to a neighbour of its own
  /// component when the roadmap path between them is over `cycle_stretch` times the direct
  /// edge (a useful cycle: Nieuwenhuisen & Overmars 2004; SPARS's stretch test), so that the
  /// roadmap is no near-tree whose paths wander. At most `cycle_checks` such motions are
  /// checked per new vertex and component. 0 = none (the default: on the bundled problems
  /// they shorten paths by 10-25 % but cost build time, and the shorter paths, closer to the
  /// walls, cost more to re-validate; docs/benchmarks.md, "Big roadmaps"). @pre 0 or >= 1,
  /// finite
  double cycle_stretch{0.0};
  unsigned cycle_checks{1};
  std::size_t batch_size{32};       ///< samples drawn per batch (the unit of determinism)
  unsigned shortcut_attempts{100};  ///< random shortcut tries per candidate path
  /// Rounds of simplifyPath (path_tools.h) after the shortcut: points on segments, partial
  /// shortcuts, a greedy pass; 0 = the shortcut alone. A simplified path that fails the fine
  /// re-check falls back to the shortcut one.
  unsigned simplify_rounds{0};
  double revalidate_scale{0.1};  ///< segment scale of the final path check (0.1 = 10x finer)
  /// Counts the samples drawn as the roadmap grows (a progress bar on a terminal); not owned,
  /// may be null. Never changes what is planned.
  Progress* progress{nullptr};
};

/// Whether `weight` may be PlannerConfig::neighbor_rotation_weight: finite and >= 0.
[[nodiscard]] inline bool validNeighborRotationWeight(double weight) {
  return weight >= 0.0 && std::isfinite(weight);
}

/// @throws InputError for threads outside 1..maxThreads() (core/checks.h), batch_size == 0, a
///         neighbour rotation weight below 0 or not finite, a cycle stretch neither 0 nor a
///         finite number >= 1, or revalidate_scale outside (0, 1]:
///         one line in the shared form of core/checks.h naming the setting ("planner threads:
///         must be in 1..16 (8 x the 2 hardware threads), got 0").
void validatePlannerConfig(const PlannerConfig& config);

/// "prm", "lazyprm", "prmstar", "rrtconnect", "portfolio" (PRM and RRT-Connect in turns).
[[nodiscard]] std::vector<std::string> plannerNames();
/// The planner of `voxprm plan`, `bench` and the Python module's plan() when none is named: the
/// portfolio, whose time against OMPL's best planner is the most even over the bundled problems
/// (docs/benchmarks.md, "Two planners in turns").
inline constexpr const char* kDefaultPlanner = "portfolio";
/// The planners that build a roadmap (what `roadmap build` and multi-query roadmaps take):
/// "prm", "lazyprm", "prmstar".
[[nodiscard]] std::vector<std::string> roadmapPlannerNames();
/// @throws InputError "unknown planner '<name>' (valid: prm, lazyprm, prmstar, rrtconnect,
///         portfolio)", or
///         as validatePlannerConfig.
[[nodiscard]] std::unique_ptr<Planner> makePlanner(std::string_view name, PlanningContext context,
                                                   const PlannerConfig& config = {});

}  // namespace voxprm
