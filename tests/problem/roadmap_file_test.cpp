// The .vxr roadmap file: the hash is XXH64, a save/load round trip keeps every vertex, edge,
// component and counter (and the voxel map), a loaded roadmap grows on as the original, a file
// for another problem or a damaged file is refused with its exact message, and a save killed at
// random moments leaves either the old or the new file, never a broken one.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "../planning/synthetic_problems.h"
#include "../support/input_error.h"
#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/core/rng.h"
#include "voxprm/problem/roadmap_file.h"

namespace voxprm {
namespace {

constexpr double kGenerous = 60.0;

std::filesystem::path scratch() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() /
             ("voxprm_roadmap_file_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

struct ScratchCleanup : ::testing::Environment {
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(scratch(), ec);
  }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

/// The synthetic wall-with-a-hole problem as a Problem (built in code: no cfg path).
Problem wallProblem(double world_shift_x = 0.0) {
  auto p = testing::wallWithHole();
  Problem pb;
  pb.name = "wall";
  pb.robot = std::move(p.robot);
  pb.world = std::move(p.world);
  for (Vec3& v : pb.world.vertices) v.x() += world_shift_x;
  pb.start = p.start;
  pb.goal = p.goal;
  pb.volume_cfg = pb.bounds = testing::cube(0, 10);
  return pb;
}

RoadmapOptions uniformOptions() {
  RoadmapOptions o;
  o.sampler = "uniform";
  o.seed = 3;
  return o;
}

bool samePose(const Pose& a, const Pose& b) { return a.p == b.p && a.q.coeffs() == b.q.coeffs(); }

void expectSameRoadmap(const RoadmapPlanner& a, const RoadmapPlanner& b) {
  ASSERT_EQ(a.roadmap().vertexCount(), b.roadmap().vertexCount());
  for (std::uint32_t v = 0; v < a.roadmap().vertexCount(); ++v)
    ASSERT_TRUE(samePose(a.roadmap().pose(v), b.roadmap().pose(v))) << v;
  EXPECT_EQ(a.edges(), b.edges());
  EXPECT_EQ(a.roadmap().componentLabels(), b.roadmap().componentLabels());
  EXPECT_EQ(a.samplesDrawn(), b.samplesDrawn());
  EXPECT_EQ(a.builder().queriesRun(), b.builder().queriesRun());
}

std::string slurp(const std::filesystem::path& f) { return readFile(f, "test file"); }
void spit(const std::filesystem::path& f, const std::string& bytes) {
  std::ofstream(f, std::ios::binary) << bytes;
}

using testing::messageOf;

TEST(ContentHash, IsXxh64WithSeedZeroAndSeesEveryBit) {
  EXPECT_EQ(contentHash64({}), 0xEF46DB3751D8E999ull);  // XXH64("", 0), the published value
  std::vector<std::byte> bytes(100);
  Rng rng(1);
  for (auto& b : bytes) b = static_cast<std::byte>(rng.below(256));
  std::set<std::uint64_t> seen;
  for (std::size_t n = 0; n <= bytes.size(); ++n) {
    const std::span<const std::byte> prefix(bytes.data(), n);
    const std::uint64_t h = contentHash64(prefix);
    EXPECT_TRUE(seen.insert(h).second) << "prefix " << n;
    for (std::size_t i = 0; i < n; ++i)
      for (int bit = 0; bit < 8; bit += 3) {
        std::vector<std::byte> flipped(bytes.begin(), bytes.begin() + static_cast<long>(n));
        flipped[i] ^= static_cast<std::byte>(1 << bit);
        ASSERT_NE(contentHash64(flipped), h) << n << " " << i << " " << bit;
      }
  }
}

TEST(RoadmapFile, RoundTripKeepsVerticesEdgesComponentsAndGrowsOnAsTheOriginal) {
  const Problem pb = wallProblem();
  RoadmapOptions o = uniformOptions();
  o.connection = ConnectionStrategy::kAllNearest;  // not the default: stored and used again
  o.neighbor_rotation_weight = 2.5;                // so is this
  o.cycle_stretch = 1.5;                           // and this
  ProblemRoadmap built(pb, o);
  PlanStats stats;
  built.planner().growTo(320, Deadline(kGenerous), stats);
  (void)built.planner().query(pb.start, pb.goal, Deadline(kGenerous));  // counts a query
  const auto file = scratch() / "round.vxr";
  built.save(file);

  const RoadmapFile c = readRoadmapFile(file);
  EXPECT_EQ(c.signature, built.signature());
  EXPECT_EQ(c.options.sampler, "uniform");
  EXPECT_EQ(c.options.planner, "prm");
  EXPECT_EQ(c.options.seed, 3u);
  EXPECT_EQ(c.options.connection, ConnectionStrategy::kAllNearest);
  EXPECT_EQ(c.options.neighbor_rotation_weight, 2.5);
  EXPECT_EQ(c.options.cycle_stretch, 1.5);
  EXPECT_EQ(c.samples_drawn, 320u);
  EXPECT_EQ(c.queries_run, built.planner().builder().queriesRun());
  EXPECT_EQ(c.cfg_path, "");
  EXPECT_FALSE(c.voxel_map.has_value());
  EXPECT_EQ(c.edges, built.planner().edges());

  const auto loaded = ProblemRoadmap::load(file, pb, 1);
  EXPECT_EQ(loaded->planner().config().connection, ConnectionStrategy::kAllNearest);
  EXPECT_EQ(loaded->planner().builder().neighborSpace().weights().rotation, 2.5);
  EXPECT_EQ(loaded->planner().config().cycle_stretch, 1.5);
  expectSameRoadmap(built.planner(), loaded->planner());
  EXPECT_EQ(loaded->planner().componentCount(), built.planner().componentCount());
  // Saved again, the same bytes.
  loaded->save(scratch() / "again.vxr");
  EXPECT_EQ(slurp(scratch() / "again.vxr"), slurp(file));

  built.planner().growTo(640, Deadline(kGenerous), stats);
  loaded->planner().growTo(640, Deadline(kGenerous), stats);
  expectSameRoadmap(built.planner(), loaded->planner());
  const QueryResult a = built.planner().query(pb.start, pb.goal, Deadline(kGenerous));
  const QueryResult b = loaded->planner().query(pb.start, pb.goal, Deadline(kGenerous));
  ASSERT_EQ(a.status, b.status);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_TRUE(samePose(a.path[i], b.path[i]));
}

TEST(RoadmapFile, StoresTheVoxelMapAndReusesIt) {
  const Problem pb = wallProblem();
  RoadmapOptions o;
  o.sampler = "voxel";
  o.resolution = 24;
  o.planner = "lazyprm";
  ProblemRoadmap built(pb, o);
  ASSERT_NE(built.sampler().voxel_map, nullptr);
  ASSERT_NE(built.sampler().certifier, nullptr);
  PlanStats stats;
  built.planner().growTo(96, Deadline(kGenerous), stats);
  const auto file = scratch() / "voxel.vxr";
  built.save(file);

  const RoadmapFile c = readRoadmapFile(file);
  ASSERT_TRUE(c.voxel_map.has_value());
  const VoxelMap& m = *built.sampler().voxel_map;
  EXPECT_EQ(c.voxel_map->dims, m.grid().dims());
  EXPECT_EQ(c.voxel_map->origin_world, m.grid().origin());
  EXPECT_EQ(c.voxel_map->voxel_size_m, m.voxelSize());
  EXPECT_EQ(c.voxel_map->relaxation, m.relaxation());
  EXPECT_TRUE(std::equal(m.flags().begin(), m.flags().end(), c.voxel_map->flags.begin(),
                         c.voxel_map->flags.end()));
  EXPECT_TRUE(std::equal(m.distance().begin(), m.distance().end(), c.voxel_map->distance_m.begin(),
                         c.voxel_map->distance_m.end()));
  ASSERT_FALSE(m.medialDistance().empty());
  EXPECT_TRUE(std::equal(m.medialDistance().begin(), m.medialDistance().end(),
                         c.voxel_map->medial_distance_m.begin(),
                         c.voxel_map->medial_distance_m.end()));

  const auto loaded = ProblemRoadmap::load(file, pb, 2);
  ASSERT_NE(loaded->sampler().certifier, nullptr);  // rebuilt from the stored map
  EXPECT_EQ(loaded->sampler().medial_voxels, built.sampler().medial_voxels);
  EXPECT_EQ(loaded->sampler().candidate_voxels, built.sampler().candidate_voxels);
  expectSameRoadmap(built.planner(), loaded->planner());
  built.planner().growTo(192, Deadline(kGenerous), stats);
  loaded->planner().growTo(192, Deadline(kGenerous), stats);
  expectSameRoadmap(built.planner(), loaded->planner());
  // A stored map that is not what the stored settings would build is refused, not used.
  RoadmapFile mismatched = readRoadmapFile(file);
  mismatched.options.resolution = 30;
  const auto other = scratch() / "mismatched.vxr";
  writeRoadmapFile(other, mismatched);
  EXPECT_EQ(messageOf([&] { (void)ProblemRoadmap::load(other, pb, 1); }),
            other.string() +
                ": corrupt roadmap file (stored settings: prebuilt voxel map does not fit the "
                "sampler settings (grid " +
                m.grid().dimsString() +
                " != " + GridGeometry::fromCellsLongestAxis(pb.bounds, 30).dimsString() + "))");
  const QueryResult r = loaded->planner().query(pb.start, pb.goal, Deadline(kGenerous), true);
  ASSERT_TRUE(r.solved()) << toString(r.status);
  for (std::size_t i = 0; i + 1 < r.path.size(); ++i)
    EXPECT_TRUE(loaded->checker().checkMotion(r.path[i], r.path[i + 1], 0.1));
}

TEST(RoadmapFile, RefusesAnotherProblemNamingWhatDiffers) {
  const Problem pb = wallProblem();
  ProblemRoadmap built(pb, uniformOptions());
  PlanStats stats;
  built.planner().growTo(32, Deadline(kGenerous), stats);
  const auto file = scratch() / "map.vxr";
  built.save(file);
  const std::string f = file.string();
  auto hex = [](std::uint64_t h) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "0x%016llx", static_cast<unsigned long long>(h));
    return std::string(buf);
  };

  const Problem moved = wallProblem(0.5);
  EXPECT_EQ(messageOf([&] { (void)ProblemRoadmap::load(file, moved, 1); }),
            f + ": built for a different world mesh (hash " + hex(meshHash(pb.world)) +
                " != " + hex(meshHash(moved.world)) + ")");
  Problem bigger_robot = wallProblem();
  for (Vec3& v : bigger_robot.robot.vertices) v *= 1.1;
  EXPECT_EQ(messageOf([&] { (void)ProblemRoadmap::load(file, bigger_robot, 1); }),
            f + ": built for a different robot mesh (hash " + hex(meshHash(pb.robot)) +
                " != " + hex(meshHash(bigger_robot.robot)) + ")");
  Problem wider = wallProblem();
  wider.bounds.max.x() = 12;
  EXPECT_EQ(messageOf([&] { (void)ProblemRoadmap::load(file, wider, 1); }),
            f + ": built for a different volume (bounds [0 0 0] - [10 10 10] != [0 0 0] - "
                "[12 10 10])");

  ProblemSignature finer = built.signature();
  finer.segment_fraction = 0.005;
  EXPECT_EQ(messageOf([&] { requireSameProblem(file, built.signature(), finer); }),
            f + ": built for a different motion resolution (0.01 != 0.005)");
  ProblemSignature weights = built.signature();
  weights.rotation_weight = 0.5;
  EXPECT_EQ(messageOf([&] { requireSameProblem(file, built.signature(), weights); }),
            f + ": built for a different SE(3) metric (weights 1 1 != 1 0.5)");
  EXPECT_EQ(messageOf([&] { requireSameProblem(file, built.signature(), built.signature()); }),
            "<no InputError>");
}

// Version 3 stores the cycle settings and the graph search's landmark distances; a version 2
// file (built before either existed) still loads: without cycles, its landmarks computed anew,
// and it grows on as it would have.
TEST(RoadmapFile, VersionTwoFilesLoadWithoutCyclesAndLandmarks) {
  const Problem pb = wallProblem();
  RoadmapOptions o = uniformOptions();
  o.cycle_stretch = 0.0;  // as version 2 files were built
  ProblemRoadmap built(pb, o);
  PlanStats stats;
  built.planner().growTo(320, Deadline(kGenerous), stats);
  const auto v3 = scratch() / "v3.vxr", v2 = scratch() / "v2.vxr";
  built.save(v3);
  writeRoadmapFile(v2, built.contents(), 2);
  const RoadmapFile c3 = readRoadmapFile(v3), c2 = readRoadmapFile(v2);
  EXPECT_EQ(c3.version, 3u);
  EXPECT_EQ(c2.version, 2u);
  EXPECT_EQ(c3.landmark_count, RoadmapPlanner::kDefaultLandmarks);
  EXPECT_EQ(c3.landmark_distances, built.planner().roadmap().landmarkDistances());
  EXPECT_EQ(c2.landmark_count, 0u);
  EXPECT_EQ(c2.options.cycle_stretch, 0.0);
  EXPECT_EQ(c2.edges, c3.edges);
  EXPECT_LT(std::filesystem::file_size(v2), std::filesystem::file_size(v3));
  const auto a = ProblemRoadmap::load(v2, pb, 1);
  const auto b = ProblemRoadmap::load(v3, pb, 1);
  EXPECT_EQ(a->planner().roadmap().landmarkCount(), 0u);
  EXPECT_EQ(b->planner().roadmap().landmarkCount(), RoadmapPlanner::kDefaultLandmarks);
  const QueryResult qa = a->planner().query(pb.start, pb.goal, Deadline(kGenerous));
  const QueryResult qb = b->planner().query(pb.start, pb.goal, Deadline(kGenerous));
  EXPECT_EQ(a->planner().roadmap().landmarkDistances(), c3.landmark_distances);  // computed
  ASSERT_EQ(qa.path.size(), qb.path.size());
  for (std::size_t i = 0; i < qa.path.size(); ++i) EXPECT_TRUE(samePose(qa.path[i], qb.path[i]));
  (void)built.planner().query(pb.start, pb.goal, Deadline(kGenerous));  // as a's
  built.planner().growTo(640, Deadline(kGenerous), stats);
  a->planner().growTo(640, Deadline(kGenerous), stats);
  expectSameRoadmap(built.planner(), a->planner());
  // With cycles, version 2 cannot hold the roadmap's settings.
  RoadmapFile cyclic = built.contents();
  cyclic.options.cycle_stretch = 2.0;
  EXPECT_THROW(writeRoadmapFile(v2, cyclic, 2), InternalError);
}

TEST(RoadmapFile, RefusesDamagedFilesWithOneLine) {
  const Problem pb = wallProblem();
  ProblemRoadmap built(pb, uniformOptions());
  PlanStats stats;
  built.planner().growTo(64, Deadline(kGenerous), stats);
  const auto good = scratch() / "good.vxr";
  built.save(good);
  const std::string bytes = slurp(good);
  const auto bad = scratch() / "bad.vxr";
  const std::string b = bad.string();
  auto refused = [&](const std::string& contents) {
    spit(bad, contents);
    return messageOf([&] { (void)readRoadmapFile(bad); });
  };

  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  EXPECT_EQ(refused(flipped), b + ": corrupt roadmap file (checksum mismatch)");
  EXPECT_EQ(refused(bytes.substr(0, bytes.size() - 1)),
            b + ": truncated roadmap file (" + std::to_string(bytes.size() - 1) +
                " bytes, expected " + std::to_string(bytes.size()) + ")");
  EXPECT_EQ(refused(bytes + "x"), b + ": corrupt roadmap file (" +
                                      std::to_string(bytes.size() + 1) + " bytes, expected " +
                                      std::to_string(bytes.size()) + ")");
  EXPECT_EQ(refused(bytes.substr(0, 20)),
            b + ": truncated roadmap file (20 bytes, expected at least 32)");
  EXPECT_EQ(refused(""), b + ": not a voxprm roadmap file (bad magic)");
  EXPECT_EQ(refused("solid cube\nfacet normal 0 0 1\n"),
            b + ": not a voxprm roadmap file (bad magic)");
  // A file whose checksum holds but whose contents do not make sense (written by hand here).
  RoadmapFile odd = readRoadmapFile(good);
  odd.options.neighbor_rotation_weight = -1;
  writeRoadmapFile(bad, odd);
  EXPECT_EQ(messageOf([&] { (void)readRoadmapFile(bad); }),
            b + ": corrupt roadmap file (neighbour rotation weight -1)");
  for (const char version : {1, 4}) {
    std::string other = bytes;
    other[8] = version;
    EXPECT_EQ(refused(other), b + ": roadmap file version " + std::to_string(version) +
                                  " is not supported (this voxprm reads versions 2 and 3)");
  }
  // Landmark distances that would break the graph search's bounds: refused at load.
  odd = readRoadmapFile(good);
  ASSERT_GT(odd.landmark_count, 0u);
  ASSERT_FALSE(odd.edges.empty());
  odd.landmark_distances[odd.edges.front().u * odd.landmark_count] += 100.0;  // jumps away
  writeRoadmapFile(bad, odd);
  EXPECT_EQ(messageOf([&] { (void)ProblemRoadmap::load(bad, pb, 1); }),
            b + ": corrupt roadmap file (landmark distances that do not fit its edges)");
  odd.landmark_count = 70;
  odd.landmark_distances.assign(70 * odd.poses.size(), 0.0);
  writeRoadmapFile(bad, odd);
  EXPECT_EQ(messageOf([&] { (void)readRoadmapFile(bad); }),
            b + ": corrupt roadmap file (landmark count 70)");
  odd = readRoadmapFile(good);
  odd.options.cycle_stretch = 0.5;
  writeRoadmapFile(bad, odd);
  EXPECT_EQ(messageOf([&] { (void)readRoadmapFile(bad); }),
            b + ": corrupt roadmap file (cycle stretch 0.5)");
  // Poses that no roadmap holds: a NaN coordinate, a quaternion that is not unit.
  odd = readRoadmapFile(good);
  odd.poses[3].p.y() = std::nan("");
  writeRoadmapFile(bad, odd);
  EXPECT_EQ(messageOf([&] { (void)readRoadmapFile(bad); }),
            b + ": corrupt roadmap file (vertex 3 has a non-finite pose)");
  odd = readRoadmapFile(good);
  odd.poses[5].q = Quat(0, 0, 2, 0);
  writeRoadmapFile(bad, odd);
  EXPECT_EQ(messageOf([&] { (void)readRoadmapFile(bad); }),
            b + ": corrupt roadmap file (vertex 5 has a quaternion of norm 2)");
  // An edge given twice.
  odd = readRoadmapFile(good);
  ASSERT_FALSE(odd.edges.empty());
  odd.edges.push_back(odd.edges.front());
  writeRoadmapFile(bad, odd);
  EXPECT_EQ(messageOf([&] { (void)readRoadmapFile(bad); }),
            b + ": corrupt roadmap file (edge " + std::to_string(odd.edges.front().u) + "-" +
                std::to_string(odd.edges.front().v) + " repeated)");
  // Dims whose product is 2^64: in 64 bits it wraps to 0 voxels, which the empty fields match.
  odd = readRoadmapFile(good);
  odd.voxel_map.emplace();
  odd.voxel_map->voxel_size_m = 1.0;
  odd.voxel_map->dims = Vec3i(1 << 21, 1 << 21, 1 << 22);
  writeRoadmapFile(bad, odd);
  EXPECT_EQ(messageOf([&] { (void)readRoadmapFile(bad); }),
            b + ": corrupt roadmap file (voxel flags runs past the end)");
  odd.voxel_map->dims = Vec3i(2, 3, 4);
  odd.voxel_map->voxel_size_m = 0.0;
  writeRoadmapFile(bad, odd);
  EXPECT_EQ(messageOf([&] { (void)readRoadmapFile(bad); }),
            b + ": corrupt roadmap file (voxel grid 2 x 3 x 4, origin 0 0 0, voxel size 0)");
  EXPECT_EQ(messageOf([&] { (void)readRoadmapFile(scratch() / "none.vxr"); }),
            "cannot read roadmap file '" + (scratch() / "none.vxr").string() + "': no such file");
  // Every truncation is refused, never parsed.
  for (std::size_t n = 0; n < bytes.size(); n += 97)
    EXPECT_NE(refused(bytes.substr(0, n)), "<no InputError>") << n;
}

/// A big synthetic roadmap (no problem needed to write one).
RoadmapFile bigRoadmap(std::uint64_t seed, std::size_t vertices) {
  RoadmapFile c;
  c.samples_drawn = seed;
  Rng rng(seed);
  const Aabb box = testing::cube(0, 10);
  c.poses.resize(vertices);
  for (auto& x : c.poses) x = Pose{rng.inBox(box), rng.rotation()};
  for (std::uint32_t v = 1; v < vertices; ++v)
    for (std::uint32_t j = 1; j <= std::min<std::uint32_t>(v, 5); ++j)
      c.edges.push_back({v - j, v, EdgeState::kValid});
  return c;
}

TEST(RoadmapFile, ASaveKilledAtRandomMomentsLeavesTheOldOrTheNewFile) {
  const auto file = scratch() / "killed.vxr";
  const auto dir = scratch() / "kill";
  std::filesystem::create_directories(dir);
  const RoadmapFile a = bigRoadmap(1, 60000), b = bigRoadmap(2, 60000);
  writeRoadmapFile(dir / "a.vxr", a);
  writeRoadmapFile(dir / "b.vxr", b);
  const std::string bytes_a = slurp(dir / "a.vxr"), bytes_b = slurp(dir / "b.vxr");
  ASSERT_NE(bytes_a, bytes_b);
  const auto target = dir / "map.vxr";
  writeRoadmapFile(target, a);

  Rng rng(42);
  constexpr int kRounds = 10;
  int saw_a = 0, saw_b = 0, mid_write = 0;
  for (int round = 0; round < kRounds; ++round) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      for (int i = round;; ++i) writeRoadmapFile(target, i % 2 ? a : b);
    }
    ::usleep(static_cast<useconds_t>(1000 + rng.below(500000)));  // a save: ~0.1 s
    ASSERT_EQ(::kill(child, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status));
    // Killed while writing: its temporary file is there (a later save removes it).
    const std::string own = "map.vxr.tmp." + std::to_string(child) + ".";
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      mid_write += entry.path().filename().string().rfind(own, 0) == 0 ? 1 : 0;
    const RoadmapFile now = readRoadmapFile(target);  // throws if broken
    const std::string bytes = slurp(target);
    ASSERT_TRUE(bytes == bytes_a || bytes == bytes_b) << "round " << round;
    EXPECT_EQ(now.samples_drawn, bytes == bytes_a ? 1u : 2u);
    (bytes == bytes_a ? saw_a : saw_b)++;
  }
  EXPECT_EQ(saw_a + saw_b, kRounds);
  // The killed writers' temporary files are the only debris; the target is never one of them.
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "a.vxr" || name == "b.vxr" || name == "map.vxr" ||
                name.rfind("map.vxr.tmp.", 0) == 0)
        << name;
  }
  // Saw the old and the new file, and killed writers mid-write (their temporary files).
  ::testing::Test::RecordProperty(
      "old_new_midwrite",
      std::to_string(saw_a) + " " + std::to_string(saw_b) + " " + std::to_string(mid_write));
  std::cout << "old " << saw_a << ", new " << saw_b << ", killed mid-write " << mid_write << "\n";
  // The next save clears the debris of the dead writers.
  writeRoadmapFile(target, a);
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 3u);  // a.vxr, b.vxr, map.vxr
  EXPECT_EQ(slurp(target), bytes_a);
}

}  // namespace
}  // namespace voxprm
