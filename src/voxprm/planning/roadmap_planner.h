#pragma once
// A multi-query roadmap (Kavraki et al. 1996's learning phase once, query phase many times):
// grown without a start or goal, then asked for paths between any two poses. See
// roadmap_planner.cpp for the query algorithm and why a query leaves the roadmap as it was.
#include <concepts>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "voxprm/planning/roadmap_builder.h"

namespace voxprm {

enum class QueryStatus {
  kSolved,        ///< a path was found and passed the fine re-validation
  kDisconnected,  ///< start and goal are not connected on the roadmap (and it was not grown)
  kTimeout,       ///< the deadline passed first
  kInvalidStart,
  kInvalidGoal,
};

/// "solved", "disconnected", "timeout", "invalid start", "invalid goal".
[[nodiscard]] std::string_view toString(QueryStatus status);

/// What one query did. Times are wall-clock seconds.
struct QueryStats {
  double validate_s{0.0};  ///< start and goal validity checks
  double connect_s{0.0};   ///< nearest neighbours and motion checks to the roadmap
  double search_s{0.0};    ///< RoadmapBuilder::findPath: A*, lazy checks, shortcut, re-validation
  double grow_s{0.0};      ///< batches added when growing
  double total_s{0.0};
  std::size_t start_edges{0};  ///< valid connections of the start (last attempt; one per
                               ///< component reached)
  std::size_t goal_edges{0};
  std::size_t connection_checks{0};  ///< motion checks made to connect start and goal
  std::size_t batches_added{0};      ///< batches grown by this query (grow only)
  double path_length{0.0};           ///< Se3Space length of the path (0 when unsolved)
  /// The query's planner counters: checks, A* searches, rejected candidates, batches grown,
  /// the roadmap after the query (start and goal removed again), the path.
  PlanStats search;

  /// Applies `f(name, value)` to every field, then to the fields of `search` that this struct
  /// does not report itself (PlanStats::forEachField but connect_s, path_length and solve_s:
  /// the query's connect_s, path_length and total_s): the one table that output writers
  /// iterate, with CheckCounters::forEachField for search.checks.
  template <class Stats, class F>
  requires std::same_as<std::remove_const_t<Stats>, QueryStats>
  static constexpr void forEachField(Stats& s, F&& f) {
    f("validate_s", s.validate_s);
    f("connect_s", s.connect_s);
    f("search_s", s.search_s);
    f("grow_s", s.grow_s);
    f("total_s", s.total_s);
    f("start_edges", s.start_edges);
    f("goal_edges", s.goal_edges);
    f("connection_checks", s.connection_checks);
    f("batches_added", s.batches_added);
    f("path_length", s.path_length);
    PlanStats::forEachField(s.search, [&](std::string_view name, auto& value) {
      if (name != "connect_s" && name != "path_length" && name != "solve_s") f(name.data(), value);
    });
  }
};

struct QueryResult {
  QueryStatus status{QueryStatus::kDisconnected};
  /// For an invalid start/goal: "start pose is invalid: out of bounds" or "goal pose is
  /// invalid: in contact with the world"; empty otherwise.
  std::string message;
  /// From the start to the goal pose (exactly those poses); every segment passed checkMotion at
  /// the config's revalidate_scale.
  std::vector<Pose> path;
  QueryStats stats;

  [[nodiscard]] bool solved() const { return status == QueryStatus::kSolved; }
};

/// An edge as stored in a file: u < v.
struct RoadmapEdge {
  std::uint32_t u{0};
  std::uint32_t v{0};
  EdgeState state{EdgeState::kValid};
  friend bool operator==(const RoadmapEdge&, const RoadmapEdge&) = default;
};

/// A roadmap built once and queried many times. Its vertices are all sampler draws (query
/// poses never stay), so a restored roadmap grows on exactly as the original would have.
/// The checker must outlive the planner. Not thread-safe: one query at a time.
class RoadmapPlanner {
 public:
  /// @pre sampler != nullptr
  /// @throws InputError as makePlanner for threads == 0, batch_size == 0 or a revalidate_scale
  ///         outside (0, 1]
  RoadmapPlanner(PrmVariant variant, const CollisionChecker& checker,
                 const StateSamplerAllocator& sampler, const PlannerConfig& config);

  /// Adds whole batches until samplesDrawn() >= target_samples or the deadline passes. Adds the
  /// call's counters to `stats` (checks, samplers, solve_s) and sets its roadmap size.
  /// @return the batches added
  std::size_t growTo(std::uint64_t target_samples, const Deadline& deadline, PlanStats& stats);
  /// Adds whole batches until the deadline passes; `stats` as growTo. @return the batches added
  std::size_t growFor(const Deadline& deadline, PlanStats& stats);

  /// Answers one query: checks start and goal, connects each to its k nearest roadmap
  /// vertices (one edge per component, nearest first; and to each other when the goal is among
  /// the start's k nearest) with checked motions, then RoadmapBuilder::findPath (A*, lazy
  /// checks, shortcut, fine re-validation).
  /// When start and goal are not connected and `grow` is true, batches are added (and start
  /// and goal reconnected) until they are or the deadline passes; the batches stay. Start and
  /// goal never stay in the roadmap; the components are as before the query except for edges
  /// findPath found invalid (removed) and batches grown.
  [[nodiscard]] QueryResult query(const Pose& start, const Pose& goal, const Deadline& deadline,
                                  bool grow = false);

  /// Computes the roadmap's landmark distances for the graph search (Roadmap::computeLandmarks,
  /// landmarks() per component) unless it has them and at most kLandmarksStaleAfter vertices
  /// were added since. query() calls it first; call it after loading or growing to keep that
  /// time out of the next query. O(landmarks() x (V + E) log V).
  void prepareQueries();
  /// Landmarks per component for the graph search (default kDefaultLandmarks; 0: SE(3)
  /// bounds alone). Query results do not depend on it, only their times.
  void setLandmarks(unsigned count);
  [[nodiscard]] unsigned landmarks() const { return landmarks_; }
  /// Adopts stored landmark distances (Roadmap::setLandmarks), and their count as landmarks().
  /// @return false (adopting nothing) when they do not fit the roadmap
  [[nodiscard]] bool adoptLandmarks(unsigned count, std::vector<double> dist);
  /// Computes landmarks() landmarks unless the roadmap has them for every vertex (to save).
  void completeLandmarks();
  static constexpr unsigned kDefaultLandmarks = 8;
  static constexpr std::size_t kLandmarksStaleAfter = Roadmap::kLandmarkMaxUncovered;

  /// Replaces the roadmap with stored vertices and edges and resumes the random streams.
  /// @pre every edge has u < v < poses.size() (else InternalError)
  void restore(std::span<const Pose> poses, std::span<const RoadmapEdge> edges,
               std::uint64_t samples_drawn, std::uint64_t queries_run);
  /// The edges (u < v, in vertex order).
  [[nodiscard]] std::vector<RoadmapEdge> edges() const;
  /// Connected components of the current edges (exact).
  [[nodiscard]] std::size_t componentCount() const;

  [[nodiscard]] const Roadmap& roadmap() const { return builder_.roadmap(); }
  [[nodiscard]] RoadmapBuilder& builder() { return builder_; }
  [[nodiscard]] const RoadmapBuilder& builder() const { return builder_; }
  [[nodiscard]] PrmVariant variant() const { return builder_.variant(); }
  [[nodiscard]] const PlannerConfig& config() const { return builder_.config(); }
  [[nodiscard]] std::uint64_t samplesDrawn() const { return builder_.samplesDrawn(); }

  /// Empties the roadmap and restarts the random streams.
  void clear() { builder_.clear(); }

 private:
  /// Adds start and goal as vertices n and n+1 and their checked edges. @return valid edges of
  /// (start, goal)
  std::pair<std::size_t, std::size_t> connect(const Pose& start, const Pose& goal,
                                              QueryStats& stats);

  RoadmapBuilder builder_;
  unsigned landmarks_{kDefaultLandmarks};
};

/// "prm", "lazyprm", "prmstar" -> the variant.
/// @throws InputError "unknown planner '<name>' (valid: prm, lazyprm, prmstar)"
[[nodiscard]] PrmVariant prmVariant(std::string_view name);
/// The variant's planner name ("prm", "lazyprm", "prmstar").
[[nodiscard]] std::string_view prmVariantName(PrmVariant variant);

}  // namespace voxprm
