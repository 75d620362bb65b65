// The voxel-map interface (VoxelField) is all the samplers and the certificate read: a map with
// other storage (here a hash map of voxels, as a sparse or rolling map would keep them) gives
// the same candidate lists, the same drawn poses and the same certified verdicts as the dense
// VoxelMap it was copied from. The hashed map's select is a brute-force scan in index order,
// so it is also an oracle for the dense map's box-clipped select.
#include <gtest/gtest.h>

#include <memory>
#include <unordered_map>
#include <vector>

#include "../support/input_error.h"
#include "voxprm/collision/certified_checker.h"
#include "voxprm/collision/clearance_certifier.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/rng.h"
#include "voxprm/geometry/robot_radii.h"
#include "voxprm/sampling/voxel_sampler.h"
#include "voxprm/voxel/rolling_map.h"
#include "voxprm/voxel/voxel_map.h"

namespace voxprm {
namespace {

class HashedField final : public VoxelField {
 public:
  explicit HashedField(const VoxelMap& dense)
      : grid_(dense.grid()),
        metric_(dense.metric()),
        relaxation_(dense.relaxation()),
        medial_distance_(dense.hasMedialDistance()) {
    for (std::size_t id = 0; id < grid_.voxelCount(); ++id)
      cells_.emplace(id, Cell{dense.occupied(id), dense.medial(id), dense.voxelDistance(id),
                              medial_distance_ ? dense.voxelMedialDistance(id) : 0.0});
  }
  const GridGeometry& grid() const override { return grid_; }
  Metric metric() const override { return metric_; }
  int relaxation() const override { return relaxation_; }
  bool occupied(std::size_t id) const override { return cells_.at(id).occupied; }
  bool medial(std::size_t id) const override { return cells_.at(id).medial; }
  double voxelDistance(std::size_t id) const override { return cells_.at(id).distance; }
  bool hasMedialDistance() const override { return medial_distance_; }
  double voxelMedialDistance(std::size_t id) const override {
    return cells_.at(id).medial_distance;
  }
  std::size_t freeVoxelCount() const override {
    std::size_t n = 0;
    for (const auto& [id, c] : cells_) n += !c.occupied;
    return n;
  }
  std::size_t medialVoxelCount() const override {
    std::size_t n = 0;
    for (const auto& [id, c] : cells_) n += c.medial;
    return n;
  }
  std::vector<std::size_t> select(const VoxelQuery& q) const override {
    std::vector<std::size_t> out;
    for (std::size_t id = 0; id < grid_.voxelCount(); ++id) {
      const Cell& c = cells_.at(id);
      if ((q.free_only && c.occupied) || (q.medial_only && !c.medial)) continue;
      if (c.distance < q.min_clearance_m || c.distance > q.max_clearance_m) continue;
      if (!(c.medial_distance <= q.max_medial_distance_m)) continue;
      if (q.box_world && !q.box_world->contains(grid_.centre(id))) continue;
      out.push_back(id);
    }
    return out;
  }

 private:
  struct Cell {
    bool occupied, medial;
    double distance, medial_distance;
  };
  GridGeometry grid_;
  Metric metric_;
  int relaxation_;
  bool medial_distance_;
  std::unordered_map<std::size_t, Cell> cells_;
};

// A room split by a wall with a square hole, a small cube robot.
struct Room {
  TriangleMesh robot = makeBox(Vec3::Constant(-0.2), Vec3::Constant(0.2));
  TriangleMesh world;
  Aabb bounds{Vec3::Zero(), Vec3(10, 5, 5)};
  Room() {
    world.append(makeBox({4.8, 0, 0}, {5.2, 5, 2}));
    world.append(makeBox({4.8, 0, 3}, {5.2, 5, 5}));
    world.append(makeBox({4.8, 0, 2}, {5.2, 2, 3}));
    world.append(makeBox({4.8, 3, 2}, {5.2, 5, 3}));
    world.append(makeBox({7, 1, 1}, {8, 2, 4}));
  }
  VoxelSamplerConfig config() const {
    VoxelSamplerConfig cfg = VoxelSamplerConfig::forMode(VoxelSamplerMode::kVoxel);
    cfg.cells_longest_axis = 40;
    cfg.free_seeds_world = {Vec3(1, 1, 1)};
    cfg.threads = 1;
    return cfg;
  }
};

TEST(VoxelField, SelectEqualsABruteForceScan) {
  const Room r;
  VoxelConfig vc;
  vc.cells_longest_axis = 40;
  vc.medial_distance = true;
  const VoxelMap dense = buildVoxelMap(r.world, r.bounds, vc);
  const HashedField hashed(dense);
  EXPECT_EQ(hashed.freeVoxelCount(), dense.freeVoxelCount());
  EXPECT_EQ(hashed.medialVoxelCount(), dense.medialVoxelCount());
  Rng rng(5);
  for (int i = 0; i < 40; ++i) {
    VoxelQuery q;
    q.free_only = rng.uniform01() < 0.8;
    q.medial_only = rng.uniform01() < 0.3;
    q.min_clearance_m = rng.uniform(-0.5, 0.6);
    q.max_clearance_m = q.min_clearance_m + rng.uniform(0.0, 2.0);
    if (rng.uniform01() < 0.5) q.max_medial_distance_m = rng.uniform(0.0, 1.0);
    if (rng.uniform01() < 0.5) {
      Aabb box{rng.inBox(r.bounds), rng.inBox(r.bounds)};
      box = Aabb{box.min.cwiseMin(box.max), box.min.cwiseMax(box.max)};
      q.box_world = box;
    }
    ASSERT_EQ(dense.select(q), hashed.select(q)) << "query " << i;
  }
  EXPECT_EQ(dense.medialVoxels(), hashed.medialVoxels());
  for (int i = 0; i < 500; ++i) {
    const Vec3 p = rng.inBox(Aabb{Vec3::Constant(-1), Vec3(11, 6, 6)});
    ASSERT_EQ(dense.clearanceAt(p), hashed.clearanceAt(p));
    ASSERT_EQ(dense.occupiedAt(p), hashed.occupiedAt(p));
    ASSERT_EQ(dense.medialDistanceAt(p), hashed.medialDistanceAt(p));
  }
}

TEST(VoxelField, TheSamplerAndTheCertificateReadOnlyTheInterface) {
  const Room r;
  const auto built = VoxelGuide::build(r.world, r.robot, r.bounds, r.config());
  ASSERT_NE(built->denseMap(), nullptr);
  const auto hashed = std::make_shared<const HashedField>(*built->denseMap());
  const auto other = VoxelGuide::fromField(hashed, r.robot, r.bounds, r.config());
  EXPECT_EQ(other->denseMap(), nullptr);
  EXPECT_EQ(built->candidates(), other->candidates());
  EXPECT_EQ(built->passageVoxels(), other->passageVoxels());
  EXPECT_EQ(built->medialVoxels(), other->medialVoxels());
  ASSERT_FALSE(built->candidates().empty());

  // The certificate over either map, on the FCL checker: the same verdicts and counts.
  const MeshChecker fcl_a(r.robot, r.world, Se3Space(r.bounds));
  const MeshChecker fcl_b(r.robot, r.world, Se3Space(r.bounds));
  const double radius = robotRadii(r.robot).circumscribed;
  const CertifiedChecker a(fcl_a, std::make_shared<const ClearanceCertifier>(
                                      built->sharedMap(), radius, r.world.bounds()));
  const CertifiedChecker b(
      fcl_b, std::make_shared<const ClearanceCertifier>(hashed, radius, r.world.bounds()));
  // Samplers on each draw the same poses from the same streams.
  VoxelSampler sa(a, built, "voxel"), sb(b, other, "voxel");
  int found = 0;
  for (int i = 0; i < 300; ++i) {
    Rng ra(900 + i), rb(900 + i);
    Pose pa, pb;
    const bool oka = sa.sample(ra, pa), okb = sb.sample(rb, pb);
    ASSERT_EQ(oka, okb) << i;
    if (!oka) continue;
    ++found;
    ASSERT_EQ(pa.p, pb.p) << i;
    ASSERT_EQ(pa.q.coeffs(), pb.q.coeffs()) << i;
    const Pose far{Vec3(pa.p.x(), 5 - pa.p.y(), pa.p.z()), pa.q};
    ASSERT_EQ(a.checkMotion(pa, far), b.checkMotion(pb, far)) << i;
  }
  EXPECT_GT(found, 200);
  EXPECT_EQ(a.counters(), b.counters());
  EXPECT_GT(a.counters().certified_states, 0u);
}

/// A rolling sensor map over the dense map's grid (lattice and window aligned with it), every
/// voxel observed as the dense map has it: occupied at the clamp's top, free at its bottom.
std::shared_ptr<RollingMap> rollingCopy(const VoxelMap& dense) {
  const GridGeometry& g = dense.grid();
  RollingMapConfig c;
  c.dims = g.dims();
  c.voxel_size = g.voxelSize();
  c.lattice_origin = g.origin();
  c.relaxation = dense.relaxation();
  c.medial_distance = dense.hasMedialDistance();
  const Vec3 centre =
      g.origin() + ((g.dims() / 2).cast<double>() + Vec3::Constant(0.5)) * g.voxelSize();
  auto map = std::make_shared<RollingMap>(c, centre);
  EXPECT_EQ(map->windowLow(), Vec3i::Zero());
  for (std::size_t id = 0; id < g.voxelCount(); ++id)
    map->setLogOdds(g.voxel(id), dense.occupied(id) ? c.clamp_max : c.clamp_min);
  (void)map->updateDistance();
  return map;
}

// A map built from sensors stands in for the dense map: filled with the same occupancy, the
// rolling window's incremental fields give the dense map's distances, medial voxels, medial
// distances and selections bit for bit, so the sampler builds the same candidates and draws
// the same poses.
TEST(VoxelField, ARollingSensorMapReadsAsTheDenseMap) {
  const Room r;
  const auto built = VoxelGuide::build(r.world, r.robot, r.bounds, r.config());
  const VoxelMap& dense = *built->denseMap();
  ASSERT_TRUE(dense.hasMedialDistance());
  const std::shared_ptr<const RollingMap> rolling = rollingCopy(dense);
  EXPECT_EQ(rolling->grid().origin(), dense.grid().origin());
  EXPECT_EQ(rolling->freeVoxelCount(), dense.freeVoxelCount());
  EXPECT_EQ(rolling->medialVoxelCount(), dense.medialVoxelCount());
  for (std::size_t id = 0; id < dense.grid().voxelCount(); ++id) {
    ASSERT_EQ(rolling->voxelDistance(id), dense.voxelDistance(id)) << id;
    ASSERT_EQ(rolling->medial(id), dense.medial(id)) << id;
    ASSERT_EQ(rolling->voxelMedialDistance(id), dense.voxelMedialDistance(id)) << id;
  }
  Rng rng(11);
  for (int i = 0; i < 40; ++i) {
    VoxelQuery q;
    q.free_only = rng.uniform01() < 0.8;
    q.medial_only = rng.uniform01() < 0.3;
    q.min_clearance_m = rng.uniform(-0.5, 0.6);
    q.max_clearance_m = q.min_clearance_m + rng.uniform(0.0, 2.0);
    if (rng.uniform01() < 0.5) q.max_medial_distance_m = rng.uniform(0.0, 1.0);
    ASSERT_EQ(dense.select(q), rolling->select(q)) << "query " << i;
  }
  const auto other = VoxelGuide::fromField(rolling, r.robot, r.bounds, r.config());
  EXPECT_EQ(built->candidates(), other->candidates());
  EXPECT_EQ(built->medialVoxels(), other->medialVoxels());
  ASSERT_FALSE(built->candidates().empty());
  const MeshChecker fcl(r.robot, r.world, Se3Space(r.bounds));
  VoxelSampler sa(fcl, built, "voxel"), sb(fcl, other, "voxel");
  for (int i = 0; i < 200; ++i) {
    Rng ra(300 + i), rb(300 + i);
    Pose pa, pb;
    ASSERT_EQ(sa.sample(ra, pa), sb.sample(rb, pb)) << i;
    ASSERT_EQ(pa.p, pb.p) << i;
  }
}

TEST(VoxelField, ABandModeNeedsTheMedialDistance) {
  const Room r;
  VoxelConfig vc;
  vc.cells_longest_axis = 40;  // no medial distance field
  const auto map = std::make_shared<const VoxelMap>(buildVoxelMap(r.world, r.bounds, vc));
  EXPECT_EQ(
      testing::messageOf([&] { (void)VoxelGuide::fromField(map, r.robot, r.bounds, r.config()); }),
      "voxel map without a medial distance field for sampler mode 'voxel'");
}

}  // namespace
}  // namespace voxprm
