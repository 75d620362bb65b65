// The sampler contract for every registered sampler, and the voxel sampler's reason to exist:
// it puts a clearly higher share of its samples in a narrow slot than uniform sampling does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>

#include "../support/input_error.h"
#include "voxprm/collision/certified_checker.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/error.h"
#include "voxprm/sampling/baseline_samplers.h"
#include "voxprm/sampling/sampler_registry.h"
#include "voxprm/sampling/voxel_sampler.h"

namespace voxprm {
namespace {

// Two rooms, x in [0, 4] and [6, 10], joined through a 2 m thick wall by a square hole of
// y, z in [lo, hi], with outer walls so that the world encloses the space [0, 10] x [0, 4]^2.
TriangleMesh twoRooms(double lo, double hi) {
  TriangleMesh world;
  world.append(makeBox({4, 0, 0}, {6, lo, 4}));
  world.append(makeBox({4, hi, 0}, {6, 4, 4}));
  world.append(makeBox({4, lo, 0}, {6, hi, lo}));
  world.append(makeBox({4, lo, hi}, {6, hi, 4}));
  world.append(makeBox({-0.2, -0.2, -0.2}, {10.2, 4.2, 0}));
  world.append(makeBox({-0.2, -0.2, 4}, {10.2, 4.2, 4.2}));
  world.append(makeBox({-0.2, -0.2, 0}, {10.2, 0, 4}));
  world.append(makeBox({-0.2, 4, 0}, {10.2, 4.2, 4}));
  world.append(makeBox({-0.2, 0, 0}, {0, 4, 4}));
  world.append(makeBox({10, 0, 0}, {10.2, 4, 4}));
  return world;
}

// The canonical two rooms: a square slot of side 0.6 around (y, z) = (2, 2); a cube robot of
// side 0.3.
struct TwoRooms {
  static constexpr double kSlot0 = 1.7, kSlot1 = 2.3;
  TriangleMesh robot = makeBox(Vec3::Constant(-0.15), Vec3::Constant(0.15));
  TriangleMesh world;
  Se3Space space{Aabb{Vec3::Zero(), Vec3(10, 4, 4)}};
  std::unique_ptr<MeshChecker> checker;
  TwoRooms() : world(twoRooms(kSlot0, kSlot1)) {
    checker = std::make_unique<MeshChecker>(robot, world, space);
  }
  // In the slot proper (a robot wholly inside the solid wall is valid under OMPL.app's surface
  // semantics, so "inside the wall's x range" is not enough).
  static bool inSlot(const Vec3& p) {
    return p.x() >= 4 && p.x() <= 6 && p.y() > kSlot0 && p.y() < kSlot1 && p.z() > kSlot0 &&
           p.z() < kSlot1;
  }
  SamplerContext context() const {
    return SamplerContext{*checker, robot, world, 1, {Vec3(2, 2, 2), Vec3(8, 2, 2)}, 64, -1};
  }
};

class EverySampler : public ::testing::TestWithParam<std::string> {};

TEST_P(EverySampler, ReturnsValidPosesDeterministically) {
  TwoRooms w;
  const PreparedSampler prepared = prepareSampler(GetParam(), w.context());
  auto a = prepared.allocator(*w.checker)(), b = prepared.allocator(*w.checker)();
  EXPECT_EQ(a->name(), GetParam());
  int found = 0;
  for (int i = 0; i < 60; ++i) {
    Rng ra(1000 + i), rb(1000 + i);
    Pose xa, xb;
    const bool oka = a->sample(ra, xa), okb = b->sample(rb, xb);
    ASSERT_EQ(oka, okb);
    if (!oka) continue;
    ++found;
    ASSERT_TRUE(w.checker->isValid(xa)) << GetParam();
    ASSERT_EQ(xa.p, xb.p);
    ASSERT_EQ(xa.q.coeffs(), xb.q.coeffs());
  }
  EXPECT_GT(found, 30) << GetParam();
  EXPECT_EQ(a->stats().calls, 60u);
  EXPECT_EQ(a->stats().successes, static_cast<std::uint64_t>(found));
}

INSTANTIATE_TEST_SUITE_P(Registry, EverySampler, ::testing::ValuesIn(samplerNames()),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(SamplerRegistry, UnknownNameListsTheValidOnes) {
  TwoRooms w;
  try {
    (void)prepareSampler("magic", w.context());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "unknown sampler 'magic' (valid: uniform, gaussian, bridge, obstacle, maxclear, "
                 "medial, medial-band, voxel)");
  }
}

double slotShare(const std::string& name, int n) {
  TwoRooms w;
  const PreparedSampler prepared = prepareSampler(name, w.context());
  auto sampler = prepared.allocator(*w.checker)();
  Rng rng(7);
  int in_slot = 0, total = 0;
  for (int i = 0; i < n; ++i) {
    Pose x;
    if (!sampler->sample(rng, x)) continue;
    ++total;
    in_slot += TwoRooms::inSlot(x.p);
  }
  return total > 0 ? static_cast<double>(in_slot) / total : 0.0;
}

TEST(VoxelSampler, PutsAClearlyHigherShareInTheSlotThanUniform) {
  // Uniform: the slot is 0.72 of ~129 free cubic metres (0.6 %).
  const double uniform = slotShare("uniform", 3000);
  const double medial = slotShare("medial", 3000);
  const double band = slotShare("medial-band", 3000);
  const double voxel = slotShare("voxel", 3000);
  std::printf("slot share: uniform %.4f medial %.4f medial-band %.4f voxel %.4f\n", uniform, medial,
              band, voxel);
  EXPECT_LT(uniform, 0.02);
  EXPECT_GT(medial, 5 * std::max(uniform, 0.003));
  EXPECT_GT(band, 5 * std::max(uniform, 0.003));
  EXPECT_GT(voxel, 1.5 * std::max(uniform, 0.003));
}

// A bridge test whose first pose is drawn near the walls (bridge_near: free voxels within the
// robot's circumscribed radius of the world) starts from an invalid pose far more often than
// one drawn anywhere. Two 10 m plates 1.3 m apart in an open 20 m cube, a 1 m cube robot: a
// uniform pose touches a plate a few times in a hundred, a near one far more often, so
// near bridge tests need several times fewer validity checks per sample (13x here). Every
// sample is valid, and most lie between the plates, where the bridges are.
TEST(VoxelSampler, NearBridgeTestsNeedFewerChecksThanUniformOnes) {
  const TriangleMesh robot = makeBox(Vec3::Constant(-0.5), Vec3::Constant(0.5));
  TriangleMesh world = makeBox({5, 5, 9.15}, {15, 15, 9.35});
  world.append(makeBox({5, 5, 10.65}, {15, 15, 10.85}));
  const Se3Space space{Aabb{Vec3::Zero(), Vec3::Constant(20)}};
  const MeshChecker checker(robot, world, space);
  const SamplerContext ctx{checker, robot, world, 1, {Vec3(1, 1, 1)}, 64, -1};
  // The second pose a robot radius away (bridge_sigma=1), as wide as the gap.
  const std::string all_bridge = "voxel:uniform=0,gaussian=0,bridge=1,bridge_sigma=1";
  struct Result {
    double checks_per_sample;
    double between_share;
  };
  auto run = [&](const std::string& name) {
    auto s = prepareSampler(name, ctx).allocator(ctx.checker)();
    int between = 0;
    for (int i = 0; i < 200; ++i) {
      Rng rng(900 + i);
      Pose x;
      if (!s->sample(rng, x)) continue;
      EXPECT_TRUE(checker.isValid(x)) << name;
      between += x.p.z() > 9.35 && x.p.z() < 10.65;
    }
    const double n = static_cast<double>(std::max<std::uint64_t>(s->stats().successes, 1));
    EXPECT_GT(s->stats().successes, 0u) << name;
    return Result{static_cast<double>(s->stats().validity_checks) / n, between / n};
  };
  const Result plain = run(all_bridge + ",bridge_near=0");
  const Result near = run(all_bridge + ",bridge_near=1");
  std::printf(
      "bridge samples: first pose anywhere %.1f checks each, %.2f between the plates; "
      "near %.1f, %.2f\n",
      plain.checks_per_sample, plain.between_share, near.checks_per_sample, near.between_share);
  EXPECT_LT(near.checks_per_sample, plain.checks_per_sample / 3);
  EXPECT_GT(near.between_share, 0.5);
}

TEST(VoxelSampler, AlignedRotationsFitARodThroughTheSlot) {
  // A rod (0.1 x 0.1 x 1.2, long along its z) fits the 0.6 x 0.6 x 2 slot only lying along x,
  // within about 22 degrees (every voxel centre in the slot is at least 0.097 from its walls).
  // At the voxel centres inside the slot, passage-aligned rotations must be valid most of the
  // time, and far more often than uniform ones at the same places.
  TwoRooms w;
  const TriangleMesh rod = makeBox(Vec3(-0.05, -0.05, -0.6), Vec3(0.05, 0.05, 0.6));
  const MeshChecker checker(rod, w.world, w.space);
  VoxelSamplerConfig cfg = VoxelSamplerConfig::forMode(VoxelSamplerMode::kVoxel);
  cfg.cells_longest_axis = 64;
  cfg.aligned_fraction = 1.0;
  cfg.free_seeds_world = {Vec3(2, 2, 2)};
  const auto guide = VoxelGuide::build(w.world, rod, w.space.bounds(), cfg);
  EXPECT_NEAR(std::abs(guide->robotAxes().axes.col(2).z()), 1.0, 1e-9);
  Rng rng(11);
  int voxels = 0, aligned = 0, uniform = 0, tries = 0;
  for (std::size_t id : guide->candidates()) {
    const Vec3 c = guide->map().grid().centre(id);
    if (!TwoRooms::inSlot(c) || c.x() < 4.6 || c.x() > 5.4) continue;
    ++voxels;
    for (int i = 0; i < 50; ++i, ++tries) {
      aligned += checker.isValid(Pose{c, guide->alignedRotation(id, rng)});
      uniform += checker.isValid(Pose{c, rng.rotation()});
    }
  }
  ASSERT_GT(voxels, 10);
  std::printf("slot voxels %d: aligned valid %d, uniform valid %d of %d\n", voxels, aligned,
              uniform, tries);
  EXPECT_GT(aligned, tries / 2);
  EXPECT_GT(aligned, 5 * std::max(uniform, 1));
  // The same rod with its reference point 0.3 off its centre, across its thin axis: an aligned
  // candidate is centred by the rod's centroid, so it still fits (placing the reference point
  // at the voxel would put the rod into the slot's wall).
  const TriangleMesh offset = rod.translated(Vec3(0.3, 0, 0));
  const MeshChecker offset_checker(offset, w.world, w.space);
  const auto offset_guide = VoxelGuide::build(w.world, offset, w.space.bounds(), cfg);
  int offset_valid = 0, offset_tries = 0;
  for (int i = 0; i < 8000 && offset_tries < 1000; ++i) {
    bool is_aligned = false;
    const Pose x = offset_guide->candidate(rng, w.space.bounds(), &is_aligned);
    ASSERT_TRUE(is_aligned);
    const Vec3 centre = x.p + x.q * Vec3(0.3, 0, 0);
    if (!TwoRooms::inSlot(centre) || centre.x() < 4.6 || centre.x() > 5.4) continue;
    ++offset_tries;
    offset_valid += offset_checker.isValid(x);
  }
  ASSERT_GT(offset_tries, 20);
  EXPECT_GT(offset_valid, offset_tries / 2) << offset_valid << " of " << offset_tries;
  // Same seed, same rotations.
  Rng a(5), b(5);
  const std::size_t id = guide->candidates().front();
  EXPECT_TRUE(guide->alignedRotation(id, a).isApprox(guide->alignedRotation(id, b)));
}

TEST(VoxelSampler, PassageCandidatesCoverTheEntryAndExitOfATube) {
  // A 2 m thick wall at x in [4, 6] with a square tube of side 0.46 (one voxel of the 64-cell
  // grid inside); a rod 0.3 x 0.3 x 1.2 fits through it only lying along x. A valid pose that
  // straddles a mouth of the tube (the rod's centre in a room, 0.1 to 0.5 from the wall, on
  // the tube's line, the rod along it) is part in the tube and part in a room: the passage entry
  // and exit the report found under-sampled. Swept passage candidates must produce many of them,
  // and far more than plain aligned candidates (the voxels before the wall see a wall, not a tube,
  // and turn the rod along it). Without the sweep, passage candidates give none either.
  constexpr double kLo = 1.72, kHi = 2.18;
  const TriangleMesh world = twoRooms(kLo, kHi);
  const Se3Space space(Aabb{Vec3::Zero(), Vec3(10, 4, 4)});
  const TriangleMesh rod = makeBox(Vec3(-0.15, -0.15, -0.6), Vec3(0.15, 0.15, 0.6));
  const MeshChecker checker(rod, world, space);
  VoxelSamplerConfig cfg = VoxelSamplerConfig::forMode(VoxelSamplerMode::kVoxel);
  cfg.cells_longest_axis = 64;
  cfg.aligned_fraction = 1.0;
  cfg.passage_fraction = 1.0;
  cfg.free_seeds_world = {Vec3(2, 2, 2), Vec3(8, 2, 2)};
  const auto guide = VoxelGuide::build(world, rod, space.bounds(), cfg);
  const VoxelField& map = guide->map();
  const double narrow = 0.15 + 10.0 / 64;  // the rod's half width plus a voxel
  ASSERT_FALSE(guide->passageVoxels().empty());
  int in_tube = 0;
  for (std::size_t id : guide->passageVoxels()) {
    EXPECT_TRUE(map.medial(id)) << id;
    EXPECT_LT(map.voxelDistance(id), narrow) << id;
    EXPECT_TRUE(std::binary_search(guide->candidates().begin(), guide->candidates().end(), id));
    const Vec3 c = map.grid().centre(id);
    in_tube += c.x() > 4 && c.x() < 6 && c.y() > kLo && c.y() < kHi && c.z() > kLo && c.z() < kHi;
  }
  EXPECT_GT(in_tube, 5);
  const auto straddles = [&](const Pose& x) {
    const Vec3 c = x.p;  // the rod's centroid is its reference point
    // Centre in a room, 0.1 to 0.5 from the wall, along x: an end of the rod is in the tube.
    const double out = std::max(4 - c.x(), c.x() - 6);
    const bool mouth = out > 0.1 && out < 0.5 && std::abs((x.q * Vec3::UnitZ()).x()) > 0.95;
    return mouth && c.y() > kLo && c.y() < kHi && c.z() > kLo && c.z() < kHi && checker.isValid(x);
  };
  Rng rng(3);
  int swept = 0, plain = 0;
  for (int i = 0; i < 4000; ++i) {
    swept += straddles(guide->passageCandidate(rng, space.bounds()));
    plain += straddles(guide->candidate(rng, space.bounds()));
  }
  std::printf("valid poses straddling a tube mouth: swept %d, plain aligned %d of 4000\n", swept,
              plain);
  EXPECT_GT(swept, 40);
  EXPECT_GT(swept, 5 * std::max(plain, 1));
  // Same seed, same candidate.
  Rng a(9), b(9);
  const Pose pa = guide->passageCandidate(a, space.bounds()),
             pb = guide->passageCandidate(b, space.bounds());
  EXPECT_EQ(pa.p, pb.p);
  EXPECT_TRUE(pa.q.isApprox(pb.q));
  // Without a passage share no pool is built.
  cfg.passage_fraction = 0.0;
  EXPECT_TRUE(VoxelGuide::build(world, rod, space.bounds(), cfg)->passageVoxels().empty());
}

TEST(VoxelSampler, AnEmptyPassagePoolLeavesTheDrawsAsWithoutIt) {
  // One box in open space: its medial voxels are metres away, wider than the small cube robot
  // needs, so the pool is empty and a passage share must not change a single draw.
  const TriangleMesh world = makeBox(Vec3::Constant(4), Vec3::Constant(6));
  const TriangleMesh robot = makeBox(Vec3::Constant(-0.1), Vec3::Constant(0.1));
  const Se3Space space(Aabb{Vec3::Zero(), Vec3::Constant(10)});
  const MeshChecker checker(robot, world, space);
  VoxelSamplerConfig cfg = VoxelSamplerConfig::forMode(VoxelSamplerMode::kVoxel);
  cfg.passage_fraction = 0.0;
  const auto without = VoxelGuide::build(world, robot, space.bounds(), cfg);
  cfg.passage_fraction = 0.5;
  const auto with = VoxelGuide::build(world, robot, space.bounds(), cfg);
  ASSERT_TRUE(with->passageVoxels().empty());
  ASSERT_FALSE(with->candidates().empty());
  Rng a(4), b(4);
  const auto valid = [&](const Pose& x) { return checker.isValid(x); };
  const auto settle = [&](const Pose& x) { return checker.settle(x); };
  const auto by_fcl = [&](const Pose& x) { return !checker.inContact(x); };
  for (int i = 0; i < 200; ++i) {
    Pose pa, pb;
    ASSERT_EQ(without->drawValid(a, space.bounds(), 10, 0.0, valid, settle, by_fcl, pa),
              with->drawValid(b, space.bounds(), 10, 0.0, valid, settle, by_fcl, pb));
    ASSERT_EQ(pa.p, pb.p) << i;
    ASSERT_EQ(pa.q.coeffs(), pb.q.coeffs()) << i;
  }
}

// The voxel mixture's bridge test (lazyBridgeFrom) accepts exactly the midpoints bridgeFrom
// accepts from the same first pose and stream, with fewer FCL calls: first poses near the walls
// (a world vertex and a Gaussian step), as the mixture's are. Without triangle verdicts, so that
// FCL decides the poses near the walls.
TEST(VoxelSampler, TheLazyBridgeTestAcceptsWhatTheBridgeTestAccepts) {
  TwoRooms w;
  SamplerContext context = w.context();
  context.options = "triangles=0";
  const PreparedSampler prepared = prepareSampler("voxel", context);
  ASSERT_NE(prepared.certifier, nullptr);
  const MeshChecker eager_fcl(w.robot, w.world, w.space), lazy_fcl(w.robot, w.world, w.space);
  const CertifiedChecker eager(eager_fcl, prepared.certifier), lazy(lazy_fcl, prepared.certifier);
  const auto valid = [&](const Pose& x) { return eager.isValid(x); };
  const auto settle = [&](const Pose& x) { return lazy.settle(x); };
  const auto by_fcl = [&](const Pose& x) { return !lazy.inContact(x); };
  const Aabb& bounds = w.space.bounds();
  int accepted = 0;
  Rng draw(11);
  for (int i = 0; i < 6000; ++i) {
    const Vec3 v = w.world.vertices[draw.below(w.world.vertices.size())];
    const Vec3 p = (v + 0.2 * Vec3(draw.normal(), draw.normal(), draw.normal()))
                       .cwiseMax(bounds.min)
                       .cwiseMin(bounds.max);
    const Pose a{p, draw.rotation()};
    Rng ra(100 + i), rb(100 + i);
    Pose oa, ob;
    const bool ok_eager = bridgeFrom(a, bounds, 0.3, ra, valid, oa);
    const bool ok_lazy = lazyBridgeFrom(a, bounds, 0.3, rb, settle, by_fcl, ob);
    ASSERT_EQ(ok_eager, ok_lazy) << i;
    if (!ok_eager) continue;
    ++accepted;
    ASSERT_EQ(oa.p, ob.p) << i;
    ASSERT_EQ(oa.q.coeffs(), ob.q.coeffs()) << i;
  }
  EXPECT_GT(accepted, 20);
  EXPECT_LT(lazy.counters().fcl_calls, eager.counters().fcl_calls);
  std::printf("bridge tests: %d accepted, FCL calls eager %llu, lazy %llu\n", accepted,
              static_cast<unsigned long long>(eager.counters().fcl_calls),
              static_cast<unsigned long long>(lazy.counters().fcl_calls));
}

// Through the sampler (VoxelSampler::settle and accept), all-bridge draws count each pose they
// ask about once: the sampler's validity checks are the checker's state checks, its attempts
// add the poses the robot-aware test turned down, and every accepted pose is valid.
TEST(VoxelSampler, BridgeDrawsCountEachPoseAskedAboutOnce) {
  TwoRooms w;
  SamplerContext context = w.context();
  context.options = "uniform=0,gaussian=0,bridge=1,triangles=0";
  const PreparedSampler prepared = prepareSampler("voxel", context);
  const BoundSampler bound(prepared, *w.checker);
  const CollisionChecker& checker = bound.checker();
  auto sampler = bound.allocator()();
  const std::uint64_t checks0 = checker.counters().state_checks;
  int found = 0;
  for (int i = 0; i < 300; ++i) {
    Rng rng(500 + i);
    Pose x;
    if (!sampler->sample(rng, x)) continue;
    ++found;
    ASSERT_TRUE(checker.isValid(x));
  }
  const SamplerStats& st = sampler->stats();
  EXPECT_GT(found, 20);
  EXPECT_EQ(st.successes, static_cast<std::uint64_t>(found));
  EXPECT_EQ(st.validity_checks + found, checker.counters().state_checks - checks0);  // + isValid
  EXPECT_GE(st.attempts, st.validity_checks);
  EXPECT_GT(checker.counters().certified_states, 0u);
}

TEST(VoxelSampler, MedialModeDrawsOnlyNearMedialVoxels) {
  TwoRooms w;
  VoxelSamplerConfig cfg = VoxelSamplerConfig::forMode(VoxelSamplerMode::kMedial);
  cfg.cells_longest_axis = 64;
  cfg.free_seeds_world = {Vec3(2, 2, 2)};
  const auto guide = VoxelGuide::build(w.world, w.robot, w.space.bounds(), cfg);
  ASSERT_FALSE(guide->candidates().empty());
  Rng rng(3);
  const double h = guide->map().voxelSize();
  for (int i = 0; i < 500; ++i) {
    const Pose x = guide->candidate(rng, w.space.bounds());
    const auto id = guide->map().grid().linearAt(x.p);
    ASSERT_TRUE(id.has_value());
    // Within the voxel of a medial voxel: the dither stays inside it.
    const Vec3i v = guide->map().grid().voxelContaining(x.p);
    const Vec3 c = guide->map().grid().centre(v);
    ASSERT_LE((x.p - c).cwiseAbs().maxCoeff(), 0.5 * h + 1e-9);
    ASSERT_TRUE(guide->map().medial(*id));
  }
}

TEST(VoxelSampler, WeightThinsOpenSpaceAndDropsSureCollisions) {
  TwoRooms w;
  VoxelSamplerConfig cfg = VoxelSamplerConfig::forMode(VoxelSamplerMode::kVoxel);
  cfg.cells_longest_axis = 64;
  const auto guide = VoxelGuide::build(w.world, w.robot, w.space.bounds(), cfg);
  const double h = guide->map().voxelSize();
  EXPECT_DOUBLE_EQ(guide->weight(h), 1.0);
  // weight ~ clearance^-alpha above the reference clearance.
  EXPECT_NEAR(guide->weight(10 * h), std::pow(0.1, cfg.clearance_alpha), 1e-12);
  EXPECT_GT(guide->radii().inscribed, 0.1);  // the cube's centre is inside it
  EXPECT_EQ(guide->weight(0.0), 0.0);        // every orientation collides where d < r - e
}

// The two rooms' outer walls stand 0.2 m past the bounds, within the cube's reach (R = 0.26):
// without triangle verdicts the certifier gets a map of its own that holds them, at the
// sampler's voxel size, and so certifies more poses near the walls, none in contact (FCL); with
// them, or when the reachable world would grow the map past 4x, the sampler's map serves.
TEST(VoxelSampler, WithoutTriangleVerdictsTheCertifierMapHoldsTheReachableWorld) {
  TwoRooms w;
  const PreparedSampler shared = prepareSampler("voxel", w.context());
  const PreparedSampler own = prepareSampler("voxel:triangles=0", w.context());
  ASSERT_NE(shared.certifier, nullptr);
  ASSERT_NE(own.certifier, nullptr);
  EXPECT_EQ(&shared.certifier->map(), shared.voxel_map.get());
  EXPECT_FALSE(shared.certifier->worldInsideGrid());
  EXPECT_NE(&own.certifier->map(), own.voxel_map.get());
  EXPECT_TRUE(own.certifier->worldInsideGrid());
  EXPECT_EQ(own.certifier->map().voxelSize(), own.voxel_map->voxelSize());
  const Aabb reach = ClearanceCertifier::reachableWorld(w.world.bounds(), w.space.bounds(),
                                                        own.certifier->robotRadius());
  const Aabb grid = own.certifier->map().grid().bounds();
  EXPECT_TRUE(grid.contains(reach.min) && grid.contains(reach.max));
  Rng rng(41);
  int by_shared = 0, by_own = 0;
  for (int i = 0; i < 4000; ++i) {
    const Pose x{rng.inBox(w.space.bounds()), rng.rotation()};
    by_shared += shared.certifier->certifiesPose(x);
    if (own.certifier->certifiesPose(x)) {
      ++by_own;
      ASSERT_FALSE(w.checker->inContact(x)) << x.p.transpose();
    }
  }
  EXPECT_GT(by_own, by_shared + by_shared / 20) << by_own << " against " << by_shared;
  // A rod of R = 6 in a 10 x 4 x 4 space, over a floor 5 m below that reaches 6 m past the
  // rooms: its reachable world is some 20x the bounds' volume.
  const TriangleMesh rod = makeBox(Vec3(-6, -0.05, -0.05), Vec3(6, 0.05, 0.05));
  TriangleMesh world = w.world;
  world.append(makeBox(Vec3(-6, -6, -5.5), Vec3(16, 10, -5)));
  const MeshChecker checker(rod, world, w.space);
  const SamplerContext ctx{checker, rod, world, 1, {}, 64, -1};
  const PreparedSampler big = prepareSampler("voxel:triangles=0", ctx);
  EXPECT_EQ(&big.certifier->map(), big.voxel_map.get());
  EXPECT_FALSE(big.certifier->worldInsideGrid());
}

TEST(VoxelSamplerConfig, RejectsBadValues) {
  VoxelSamplerConfig c;
  c.relaxation = 27;
  try {
    c.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "voxel sampler setting 'relaxation': must be in 0..26, got 27");
  }
  c = {};
  c.uniform_fraction = 1.5;
  EXPECT_THROW(c.validate(), InputError);
  c = {};
  c.passage_fraction = 1.5;
  EXPECT_EQ(testing::messageOf([&] { c.validate(); }),
            "voxel sampler setting 'passage': must be in [0, 1], got 1.5");
}

TEST(GaussianPose, StaysInBoundsAndNearForSmallDeviation) {
  const Se3Space space(Aabb{Vec3::Zero(), Vec3::Constant(10)});
  Rng rng(2);
  const Pose near{Vec3(5, 5, 5), Quat::Identity()};
  double mean_rot = 0;
  for (int i = 0; i < 2000; ++i) {
    const Pose x = gaussianPose(space, near, 0.1, rng);
    ASSERT_TRUE(space.satisfiesBounds(x));
    ASSERT_LT((x.p - near.p).norm(), 1.0);
    mean_rot += rotationDistance(x.q, near.q) / 2000;
  }
  // OMPL scales the tangent deviation so that the expected quaternion distance is about sd.
  EXPECT_NEAR(mean_rot, 0.1, 0.04);
}

// An open 100 m cube with one 40 m block in the middle and a 1 m cube robot, on a 32-cell grid.
struct BlockInCube {
  TriangleMesh robot = makeBox(Vec3::Constant(-0.5), Vec3::Constant(0.5));
  TriangleMesh world = makeBox(Vec3::Constant(30), Vec3::Constant(70));
  Se3Space space{Aabb{Vec3::Zero(), Vec3::Constant(100)}};
  MeshChecker checker{robot, world, space};
  SamplerContext ctx{checker, robot, world, 1, {Vec3(10, 10, 10)}, 32, -1};

  using Draws = std::vector<std::optional<Pose>>;
  /// kCalls sample calls of sampler `name`, one seed each, after beginBatch(drawn) when given.
  static constexpr int kCalls = 600;
  [[nodiscard]] Draws draws(const std::string& name, std::optional<std::uint64_t> drawn) const {
    auto s = prepareSampler(name, ctx).allocator(ctx.checker)();
    if (drawn) s->beginBatch(*drawn);
    Draws out;
    for (int i = 0; i < kCalls; ++i) {
      Rng rng(300 + i);
      Pose x;
      out.push_back(s->sample(rng, x) ? std::optional<Pose>(x) : std::nullopt);
    }
    return out;
  }
  [[nodiscard]] static bool same(const Draws& a, const Draws& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (a[i].has_value() != b[i].has_value()) return false;
      if (a[i] && (a[i]->p != b[i]->p || a[i]->q.coeffs() != b[i]->q.coeffs())) return false;
    }
    return true;
  }
  /// The calls that returned a pose.
  [[nodiscard]] static std::ptrdiff_t successes(const Draws& d) {
    return std::count_if(d.begin(), d.end(), [](const auto& x) { return x.has_value(); });
  }
};

// The voxel sampler's Gaussian share (Boor et al.'s pairs) keeps samples near the obstacle: in
// an open 100 m cube with one 40 m block in the middle, all-Gaussian samples are much closer to
// the block than all-uniform ones, and as close as the Gaussian sampler's (the pair and its
// standard deviation are OMPL's, 17 m here).
TEST(VoxelSampler, GaussianShareSamplesNearObstacles) {
  const BlockInCube w;
  const CollisionChecker& checker = w.checker;
  const SamplerContext& ctx = w.ctx;
  auto meanClearance = [&](const std::string& name, int at_least = 200, int calls = 300) {
    const PreparedSampler prepared = prepareSampler(name, ctx);
    auto s = prepared.allocator(ctx.checker)();
    double sum = 0;
    int n = 0;
    for (int i = 0; i < calls; ++i) {
      Rng rng(77 + i);
      Pose x;
      if (!s->sample(rng, x)) continue;
      EXPECT_TRUE(checker.isValid(x)) << name;
      sum += checker.clearance(x);
      ++n;
    }
    EXPECT_GT(n, at_least) << name;
    return n > 0 ? sum / n : 0.0;
  };
  const double gaussian = meanClearance("voxel:uniform=0,gaussian=1");
  const double uniform = meanClearance("voxel:uniform=1");
  const double ompl_gaussian = meanClearance("gaussian");  // OMPL's sampler, the reference
  EXPECT_LT(gaussian, 0.7 * uniform) << gaussian << " vs " << uniform;
  EXPECT_NEAR(gaussian, ompl_gaussian, 0.15 * ompl_gaussian);
  // The bridge share likewise: midpoints of two invalid poses, so on the cube's surface. Few
  // succeed here (both ends must touch the cube; about 3 % of calls, as for OMPL's bridge
  // test), but each one is close to it. The first pose anywhere, as OMPL's (near the walls, a
  // bridge over one convex block has no free midpoint: bridge_near finds none here).
  const double bridge =
      meanClearance("voxel:uniform=0,gaussian=0,bridge=1,bridge_near=0", 30, 2000);
  const double ompl_bridge = meanClearance("bridge", 30, 2000);
  EXPECT_LT(bridge, 0.2 * uniform) << bridge << " vs " << uniform;
  EXPECT_LT(ompl_bridge, 0.2 * uniform) << ompl_bridge << " vs " << uniform;
  EXPECT_NEAR(bridge, ompl_bridge, 0.25 * ompl_bridge);

  VoxelSamplerConfig c;
  c.uniform_fraction = 0.7;
  c.gaussian_fraction = 0.5;
  EXPECT_EQ(testing::messageOf([&] { c.validate(); }),
            "voxel sampler setting 'gaussian': must be in [0, 0.3], got 0.5");
  // Shares that sum to 1 in decimal pass, though not in binary.
  c.uniform_fraction = 0.3;
  c.gaussian_fraction = 0.3;
  c.bridge_fraction = 0.4;
  EXPECT_NO_THROW(c.validate());
  c.uniform_fraction = 0.7;
  c.gaussian_fraction = 0.2;
  c.bridge_fraction = 0.2;
  EXPECT_EQ(testing::messageOf([&] { c.validate(); }),
            "voxel sampler setting 'bridge': must be in [0, 0.1], got 0.2");
}

TEST(VoxelSampler, TheLateBridgeShareFollowsTheSamplesDrawn) {
  const BlockInCube w;
  auto draws = [&](const std::string& name, std::optional<std::uint64_t> drawn) {
    return w.draws(name, drawn);
  };
  const auto same = &BlockInCube::same;
  // First poses anywhere (bridge_near=0): near the one convex block no bridge succeeds, and
  // all-failures would compare equal whatever the shares.
  const std::string late = "voxel:uniform=0,gaussian=0,late_bridge=1,late_after=10,bridge_near=0";
  const auto no_bridge = draws("voxel:uniform=0,gaussian=0", std::nullopt);
  const auto all_bridge = draws("voxel:uniform=0,gaussian=0,bridge=1,bridge_near=0", std::nullopt);
  // Some bridges succeed (12 of the 600 calls), so that the comparisons below are not of
  // all-failure draws.
  ASSERT_GE(BlockInCube::successes(all_bridge), 8);
  ASSERT_FALSE(same(no_bridge, all_bridge));
  // Up to late_after samples the mixture is the start's; from 2 late_after on, the late one.
  EXPECT_TRUE(same(draws(late, std::nullopt), no_bridge));
  EXPECT_TRUE(same(draws(late, 10), no_bridge));
  EXPECT_TRUE(same(draws(late, 20), all_bridge));
  EXPECT_TRUE(same(draws(late, 1000), all_bridge));
  // Half way, neither: some draws are bridge tests (few succeed here), some are candidates.
  const auto half = draws(late, 15);
  EXPECT_FALSE(same(half, no_bridge));
  EXPECT_FALSE(same(half, all_bridge));
  std::size_t failed = 0, failed_all = 0;
  for (std::size_t i = 0; i < half.size(); ++i) {
    failed += half[i] ? 0 : 1;
    failed_all += all_bridge[i] ? 0 : 1;
  }
  EXPECT_GT(failed, failed_all / 4) << failed << " of " << half.size();
  EXPECT_LT(failed, failed_all * 3 / 4) << failed << " of " << half.size();
  // Shares given without a late share hold for the whole run: all uniform stays so.
  EXPECT_TRUE(same(draws("voxel:uniform=1", 1000000), draws("voxel:uniform=1", std::nullopt)));
  EXPECT_FALSE(same(draws("voxel", 1000000), draws("voxel", std::nullopt)));
  // A bridge share given alone holds for the whole run.
  EXPECT_TRUE(same(draws("voxel:bridge=0.25", 1000000), draws("voxel:bridge=0.25", std::nullopt)));
  EXPECT_FALSE(same(draws("voxel:bridge=0.25,late_bridge=0.5", 1000000),
                    draws("voxel:bridge=0.25,late_bridge=0.5", std::nullopt)));

  VoxelSamplerConfig c;
  c.uniform_fraction = 0.5;
  c.gaussian_fraction = 0.5;
  c.late_bridge_fraction = 0.5;  // the other shares make room
  EXPECT_NO_THROW(c.validate());
  c.late_bridge_fraction = 1.5;
  EXPECT_EQ(testing::messageOf([&] { c.validate(); }),
            "voxel sampler setting 'late_bridge': must be in [0, 1], got 1.5");
  c.late_bridge_fraction = 0.25;
  c.late_after = 0;
  EXPECT_EQ(testing::messageOf([&] { c.validate(); }),
            "voxel sampler setting 'late_after': must be in 1..1073741824, got 0");
  c.late_after = 10;
  c.bridge_sigma_radii = -1;
  EXPECT_EQ(testing::messageOf([&] { c.validate(); }),
            "voxel sampler setting 'bridge_sigma': must be a finite number >= 0, got -1");
  c.bridge_sigma_radii = 0;
  c.bridge_near_radii = std::numeric_limits<double>::infinity();
  EXPECT_EQ(testing::messageOf([&] { c.validate(); }),
            "voxel sampler setting 'bridge_near': must be a finite number >= 0, got inf");
}

// The late bridge share takes its room from every other kind in proportion (b7059a2; taking it
// from the voxel candidates alone starved bugtrap of its swept passage candidates). So a late
// mixture at a given share draws exactly what the constant mixture with the scaled shares
// draws: same thresholds on the same random stream.
TEST(VoxelSampler, TheLateBridgeShareScalesTheOtherSharesInProportion) {
  const BlockInCube w;
  const std::string late = "voxel:uniform=0.5,gaussian=0.25,late_bridge=0.5,late_after=10";
  // From 2 late_after on: bridge 0.5, the others halved (candidates 0.25 -> 0.125).
  const auto full = w.draws(late, 20);
  EXPECT_TRUE(BlockInCube::same(full, w.draws("voxel:uniform=0.25,gaussian=0.125,bridge=0.5", {})));
  // Half way: bridge 0.25, the others scaled by 0.75.
  EXPECT_TRUE(BlockInCube::same(w.draws(late, 15),
                                w.draws("voxel:uniform=0.375,gaussian=0.1875,bridge=0.25", {})));
  // Taken from the candidates alone, uniform and Gaussian would keep 0.5 and 0.25.
  EXPECT_FALSE(BlockInCube::same(full, w.draws("voxel:uniform=0.5,gaussian=0.25,bridge=0.25", {})));
  // A full late share leaves no room: every draw a bridge test, whatever the start's mixture.
  // (First poses anywhere, so that some bridges succeed and the draws are not all failures.)
  const auto all_bridge = w.draws("voxel:uniform=0,gaussian=0,bridge=1,bridge_near=0", {});
  // Some bridges succeed (12 of the 600 calls), so that the comparisons below are not of
  // all-failure draws.
  ASSERT_GE(BlockInCube::successes(all_bridge), 8);
  EXPECT_TRUE(BlockInCube::same(
      w.draws("voxel:uniform=0.5,gaussian=0.5,late_bridge=1,late_after=10,bridge_near=0", 20),
      all_bridge));
  // The bridges' Gaussian step is a setting of its own: a robot radius instead of OMPL's 17 m.
  EXPECT_FALSE(BlockInCube::same(
      all_bridge, w.draws("voxel:uniform=0,gaussian=0,bridge=1,bridge_near=0,bridge_sigma=1", {})));
}

}  // namespace
}  // namespace voxprm
