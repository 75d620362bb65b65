#pragma once
// Roadmaps that last: the .vxr file (a roadmap, the planner settings that made it, the voxel
// map it was built on and a signature of its problem) and a problem's roadmap ready for
// queries. The byte layout is documented in roadmap_file.cpp.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "voxprm/collision/mesh_checker.h"
#include "voxprm/planning/roadmap_planner.h"
#include "voxprm/problem/problem.h"
#include "voxprm/sampling/sampler_registry.h"
#include "voxprm/voxel/voxel_map.h"

namespace voxprm {

/// 64-bit content hash of a byte string (a hand-written multiply-xorshift over 8-byte words,
/// four lanes; not cryptographic). Same bytes -> same hash on every platform.
[[nodiscard]] std::uint64_t contentHash64(std::span<const std::byte> bytes);
/// contentHash64 of the mesh's vertex coordinates (doubles) followed by its triangle indices.
[[nodiscard]] std::uint64_t meshHash(const TriangleMesh& mesh);

/// What a roadmap depends on besides its own settings: when any of it differs, the roadmap's
/// edges may be invalid for the problem.
struct ProblemSignature {
  std::uint64_t robot_hash{0};     ///< meshHash of the robot (reference point at the origin)
  std::uint64_t world_hash{0};     ///< meshHash of the world
  Aabb bounds;                     ///< the state space's position bounds (metres)
  double segment_fraction{0.0};    ///< the checker's motion resolution (Se3Space::segmentFraction)
  double translation_weight{1.0};  ///< the SE(3) metric (Se3Space::weights)
  double rotation_weight{1.0};
  friend bool operator==(const ProblemSignature& a, const ProblemSignature& b) {
    return a.robot_hash == b.robot_hash && a.world_hash == b.world_hash &&
           a.bounds.min == b.bounds.min && a.bounds.max == b.bounds.max &&
           a.segment_fraction == b.segment_fraction &&
           a.translation_weight == b.translation_weight && a.rotation_weight == b.rotation_weight;
  }
};

/// The signature of `problem` as checked by `checker` (bounds and motion resolution from
/// checker.space()).
[[nodiscard]] ProblemSignature problemSignature(const Problem& problem,
                                                const CollisionChecker& checker);

/// How a roadmap is (or was) made. Everything here except `threads` is stored in the file.
struct RoadmapOptions {
  std::string planner{"prm"};    ///< "prm", "lazyprm" or "prmstar"
  std::string sampler{"voxel"};  ///< a samplerNames() entry, maybe with settings ("voxel:...")
  int resolution{0};             ///< voxel samplers: cells along the longest axis (0 = default)
  int relaxation{-1};            ///< voxel samplers: medial relaxation (-1 = default)
  std::uint64_t seed{1};
  unsigned neighbors{0};  ///< k (0 = the planner's default)
  /// Which of a new vertex's k nearest PRM tries (PlannerConfig::connection).
  ConnectionStrategy connection{ConnectionStrategy::kPerComponent};
  std::size_t batch_size{32};       ///< samples per batch
  unsigned shortcut_attempts{100};  ///< per query path
  double revalidate_scale{0.1};     ///< fine re-validation scale of query paths
  /// PlannerConfig::neighbor_rotation_weight as given (0 = the robot's).
  double neighbor_rotation_weight{0.0};
  /// PlannerConfig::cycle_stretch and cycle_checks (`roadmap build --cycles 2`): shorter
  /// roadmap and final paths, but slower queries and builds on the bundled problems, so off by
  /// default (docs/benchmarks.md, "Big roadmaps"). Files of version 2 were built without (read
  /// back as 0).
  double cycle_stretch{kDefaultCycleStretch};
  unsigned cycle_checks{kDefaultCycleChecks};
  static constexpr double kDefaultCycleStretch = 0.0;
  static constexpr unsigned kDefaultCycleChecks = 1;
  /// Not stored: results do not depend on it. 1..maxThreads() (core/checks.h).
  unsigned threads{2};
  /// Not stored: counts samples as the roadmap grows (a progress bar); not owned, may be null.
  Progress* progress{nullptr};
};

/// The voxel map's fields as stored (what a voxel sampler and its certifier need).
struct StoredVoxelMap {
  Vec3 origin_world{Vec3::Zero()};
  double voxel_size_m{0.0};
  Vec3i dims{Vec3i::Zero()};
  Metric metric{Metric::euclidean};
  int relaxation{0};
  std::vector<std::uint8_t> flags;       ///< one per voxel
  std::vector<float> distance_m;         ///< one per voxel
  std::vector<float> medial_distance_m;  ///< one per voxel, or empty
};

/// The whole contents of a .vxr file.
struct RoadmapFile {
  ProblemSignature signature;
  RoadmapOptions options;          ///< threads is not stored (read back as the default)
  std::string cfg_path;            ///< absolute path of the problem's cfg when built (may be "")
  std::uint64_t samples_drawn{0};  ///< RoadmapBuilder::samplesDrawn
  std::uint64_t queries_run{0};    ///< RoadmapBuilder::queriesRun
  std::vector<Pose> poses;
  std::vector<RoadmapEdge> edges;  ///< u < v
  /// The graph search's landmark distances (Roadmap::computeLandmarks), landmark_count per
  /// vertex, by vertex; empty when not stored (version 2, or none computed).
  unsigned landmark_count{0};
  std::vector<double> landmark_distances;
  std::optional<StoredVoxelMap> voxel_map;
  std::uint32_t version{0};  ///< as read (readRoadmapFile); ignored by writeRoadmapFile
};

/// The file format version this build writes.
inline constexpr std::uint32_t kRoadmapFileVersion = 3;
/// The oldest version this build reads (version 2: no cycle settings, no landmarks).
inline constexpr std::uint32_t kOldestRoadmapFileVersion = 2;

/// Writes the file atomically (temporary name in the same folder, fsync, rename): a reader or a
/// killed writer never leaves a partial file at `file`. Temporary files of earlier writers of
/// `file` that were killed (their process is gone) are removed afterwards. `version` 2 writes
/// what older voxprm reads: no landmarks, no cycle settings (@pre cycle_stretch 0).
/// @throws InputError "cannot write '<file>': <reason>"
void writeRoadmapFile(const std::filesystem::path& file, const RoadmapFile& contents,
                      std::uint32_t version = kRoadmapFileVersion);
/// Reads and checks a file of version 2 or 3. @throws InputError with one line naming the file:
///   "<file>: not a voxprm roadmap file (bad magic)",
///   "<file>: roadmap file version <v> is not supported (this voxprm reads versions 2 and 3)",
///   "<file>: truncated roadmap file (<n> bytes, expected <m>)",
///   "<file>: corrupt roadmap file (checksum mismatch)",
///   "<file>: corrupt roadmap file (<what>)" for inconsistent contents; or readFile's message.
[[nodiscard]] RoadmapFile readRoadmapFile(const std::filesystem::path& file);

/// Refuses a file built for another problem. @throws InputError "<file>: built for a different
/// world mesh (hash <file's> != <problem's>)" (likewise "robot mesh", "volume (bounds
/// [min] - [max] != [min] - [max])", "motion resolution (<f> != <f>)", "SE(3) metric
/// (weights ... != ...)"); the first difference in that order.
void requireSameProblem(const std::filesystem::path& file, const ProblemSignature& stored,
                        const ProblemSignature& problem);

/// A problem's multi-query roadmap: the FCL checker, the planner's (certified) checker, the
/// prepared sampler and the RoadmapPlanner. Not copyable or movable (the planner refers to the
/// checker). The problem must outlive it.
class ProblemRoadmap {
 public:
  /// An empty roadmap for `problem`: builds the checker, checks the cfg's start and goal (they
  /// seed the voxel map's solid fill), prepares the sampler (builds the voxel map).
  /// @throws InputError for bad options (as PlanningSetup and makePlanner) or an invalid
  ///         start/goal "<cfg>: start pose is invalid: ...".
  ProblemRoadmap(const Problem& problem, const RoadmapOptions& options);
  /// The roadmap stored in `contents` (read from `file`), for `problem`: refuses another
  /// problem (requireSameProblem), reuses the stored voxel map (no re-voxelization).
  /// @throws InputError as requireSameProblem, or "<file>: corrupt roadmap file (...)" when the
  ///         stored map or edges do not fit.
  ProblemRoadmap(const Problem& problem, RoadmapFile contents, const std::filesystem::path& file,
                 unsigned threads);
  ~ProblemRoadmap();
  ProblemRoadmap(const ProblemRoadmap&) = delete;
  ProblemRoadmap& operator=(const ProblemRoadmap&) = delete;

  /// readRoadmapFile + the loading constructor.
  [[nodiscard]] static std::unique_ptr<ProblemRoadmap> load(const std::filesystem::path& file,
                                                            const Problem& problem,
                                                            unsigned threads);
  /// The file's contents for the current roadmap (voxel map included for voxel samplers).
  [[nodiscard]] RoadmapFile contents() const;
  /// writeRoadmapFile(file, contents()).
  void save(const std::filesystem::path& file) const;

  [[nodiscard]] RoadmapPlanner& planner() { return *planner_; }
  [[nodiscard]] const RoadmapPlanner& planner() const { return *planner_; }
  /// The planner's checker (certified by the sampler's map when it has one); its counters
  /// include the set-up's checks.
  [[nodiscard]] const CollisionChecker& checker() const { return bound_->checker(); }
  [[nodiscard]] const Problem& problem() const { return problem_; }
  [[nodiscard]] const RoadmapOptions& options() const { return options_; }
  [[nodiscard]] const ProblemSignature& signature() const { return signature_; }
  [[nodiscard]] const PreparedSampler& sampler() const { return prepared_; }
  /// Wall time (s) of the checker, start/goal checks and the sampler (voxel map build, or
  /// reuse of the stored one).
  [[nodiscard]] double preprocessSeconds() const { return preprocess_s_; }

 private:
  void prepare(const std::shared_ptr<const VoxelMap>& prebuilt);

  const Problem& problem_;
  RoadmapOptions options_;
  std::unique_ptr<MeshChecker> mesh_;
  PreparedSampler prepared_;
  std::optional<BoundSampler> bound_;
  ProblemSignature signature_;
  std::unique_ptr<RoadmapPlanner> planner_;
  double preprocess_s_{0.0};
};

}  // namespace voxprm
