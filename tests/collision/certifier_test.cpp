// Certified states and motions are never in collision: checked against FCL on many random poses
// and motions, in a synthetic world and in a bundled OMPL.app problem.
#include "voxprm/collision/clearance_certifier.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "voxprm/collision/certified_checker.h"
#include "voxprm/collision/collision_checker.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/rng.h"
#include "voxprm/geometry/robot_radii.h"
#include "voxprm/geometry/sphere_tree.h"
#include "voxprm/problem/problem.h"
#include "voxprm/voxel/voxel_map.h"

namespace voxprm {
namespace {

struct Case {
  TriangleMesh robot, world;
  Aabb bounds;
};

Case boxes() {
  Case c;
  c.robot = makeBox(Vec3(-0.6, -0.2, -0.1), Vec3(0.6, 0.2, 0.1));
  for (int i = 0; i < 6; ++i) {
    const double x = 1 + 1.5 * i;
    c.world.append(makeBox(Vec3(x, 1 + 0.5 * i, 0), Vec3(x + 0.5, 3 + 0.5 * i, 8)));
  }
  c.bounds = Aabb{Vec3::Zero(), Vec3(10, 8, 8)};
  return c;
}

Case easy() {
  const Problem pb = loadProblem(VOXPRM_DATA_DIR "/omplapp/Easy.cfg");
  return Case{pb.robot, pb.world, pb.bounds};
}

// The tuned sampler's certifier: R, the sphere tree with leaves of one voxel, and (optionally)
// triangle verdicts.
std::shared_ptr<const ClearanceCertifier> certifierFor(const Case& c, int cells, bool triangles) {
  VoxelConfig vc;
  vc.cells_longest_axis = cells;
  const auto map = std::make_shared<const VoxelMap>(buildVoxelMap(c.world, c.bounds, vc));
  return std::make_shared<const ClearanceCertifier>(
      map, robotRadii(c.robot).circumscribed, c.world.bounds(),
      buildSphereTree(c.robot, map->voxelSize()),
      triangles ? makeContactTriangles(c.robot, c.world, 1, 1ull << 30) : nullptr);
}

// FCL alone and a checker with the tuned sampler's certifier (certifierFor), for one case.
struct PlainAndCertified {
  PlainAndCertified(const Case& c, int cells, bool triangles)
      : plain(c.robot, c.world, Se3Space(c.bounds)),
        certified_base(c.robot, c.world, Se3Space(c.bounds)),
        certified(certified_base, certifierFor(c, cells, triangles)) {}
  MeshChecker plain, certified_base;
  CertifiedChecker certified;
};

// FCL alone and a checker with a certifier classify random poses and check random motions
// alike.
void expectSameAnswers(const Case& c, const CollisionChecker& plain, const CollisionChecker& with,
                       int trials, std::uint64_t seed) {
  Rng rng(seed);
  for (int i = 0; i < trials; ++i) {
    const Pose a{rng.inBox(c.bounds), rng.rotation()};
    const Pose b{rng.inBox(c.bounds), rng.rotation()};
    ASSERT_EQ(plain.classify(a), with.classify(a));
    if (plain.isValid(a)) {
      ASSERT_EQ(plain.checkMotion(a, b), with.checkMotion(a, b));
    }
  }
}

void checkCertificates(const Case& c, int cells, int trials) {
  const Se3Space space(c.bounds);
  const MeshChecker fcl(c.robot, c.world, space);  // no certifier: FCL only
  VoxelConfig vc;
  vc.cells_longest_axis = cells;
  const auto map = std::make_shared<const VoxelMap>(buildVoxelMap(c.world, c.bounds, vc));
  const ClearanceCertifier cert(map, robotRadii(c.robot).circumscribed, c.world.bounds(),
                                buildSphereTree(c.robot, map->voxelSize()));
  const ClearanceCertifier spheres_only(map, std::numeric_limits<double>::infinity(),
                                        c.world.bounds(),
                                        buildSphereTree(c.robot, map->voxelSize()));
  Rng rng(17);
  int certified_states = 0, certified_motions = 0, certified_poses = 0, tree_certified = 0;
  for (int i = 0; i < trials; ++i) {
    const Pose a{rng.inBox(c.bounds), rng.rotation()};
    if (cert.certifiesState(a.p)) {
      ++certified_states;
      ASSERT_FALSE(fcl.inContact(a)) << "certified pose in contact at " << a.p.transpose();
    }
    if (cert.certifiesPose(a)) {
      ++certified_poses;
      ASSERT_FALSE(fcl.inContact(a)) << "certified pose in contact at " << a.p.transpose() << " q "
                                     << a.q.coeffs().transpose();
    }
    // The tree alone (R = infinity turns the one-sphere test off).
    if (spheres_only.certifiesPose(a)) {
      ++tree_certified;
      ASSERT_FALSE(fcl.inContact(a)) << "tree-certified pose in contact at " << a.p.transpose()
                                     << " q " << a.q.coeffs().transpose();
    }
    // A motion to a nearby pose (any rotation change).
    Pose b{a.p + 0.05 * c.bounds.extent().norm() *
                     Vec3(rng.normal(), rng.normal(), rng.normal()).normalized(),
           rng.rotation()};
    b.p = b.p.cwiseMax(c.bounds.min).cwiseMin(c.bounds.max);
    if (cert.certifiesMotion(a.p, b.p)) {
      ++certified_motions;
      ASSERT_TRUE(cert.certifiesState(a.p));
      ASSERT_TRUE(fcl.isValid(a) && fcl.checkMotion(a, b, 0.05))
          << "certified motion collides from " << a.p.transpose() << " to " << b.p.transpose();
    }
  }
  // The certificates are not vacuous: a good share of the open space is certified, and the
  // robot's spheres certify clearly more than its one circumscribed sphere.
  EXPECT_GT(certified_states, trials / 20);
  EXPECT_GT(certified_poses, certified_states + trials / 50);
  EXPECT_GT(tree_certified, trials / 20);
  EXPECT_GT(certified_motions, trials / 40);
}

TEST(ClearanceCertifier, NeverCertifiesACollisionInASyntheticWorld) {
  checkCertificates(boxes(), 96, 3000);
}

TEST(ClearanceCertifier, NeverCertifiesACollisionOnEasy) { checkCertificates(easy(), 96, 2000); }

TEST(ClearanceCertifier, CoarseGridsStayConservative) { checkCertificates(boxes(), 24, 2000); }

// Poses close to the walls, where the sphere tree is descended deepest and a wrong skip would
// show: each pose is a random one pulled toward a random world vertex until FCL finds contact,
// then backed off in small steps; every certified pose on the way is checked.
TEST(ClearanceCertifier, SphereCertificatesHoldRightAtTheWalls) {
  const Case c = easy();
  const Se3Space space(c.bounds);
  const MeshChecker fcl(c.robot, c.world, space);
  const auto shared_cert = certifierFor(c, 80, false);
  const ClearanceCertifier& cert = *shared_cert;
  const VoxelField* map = &cert.map();
  Rng rng(23);
  int certified = 0, near_misses = 0;
  for (int i = 0; i < 300; ++i) {
    const Pose a{rng.inBox(c.bounds), rng.rotation()};
    const Vec3 target = c.world.vertices[rng.below(c.world.vertices.size())];
    for (int s = 0; s <= 40; ++s) {
      const Pose x{a.p + (s / 40.0) * (target - a.p), a.q};
      const bool contact = fcl.inContact(x);
      if (cert.certifiesPose(x)) {
        ++certified;
        ASSERT_FALSE(contact) << "sphere-certified pose in contact at " << x.p.transpose();
        // Certified one step before contact and within a voxel of the world (FCL distance):
        // the test reaches the tight cases.
        const Pose next{a.p + ((s + 1) / 40.0) * (target - a.p), a.q};
        if (s < 40 && fcl.inContact(next) && fcl.clearance(x) < map->voxelSize()) ++near_misses;
      }
      if (contact) break;
    }
  }
  EXPECT_GT(certified, 1000);
  EXPECT_GT(near_misses, 0);
}

TEST(ClearanceCertifier, CheckerWithCertifierGivesTheSameAnswers) {
  const Case c = boxes();
  PlainAndCertified k(c, 64, false);
  const CollisionChecker& plain = k.plain;
  const CollisionChecker& certified = k.certified;
  expectSameAnswers(c, plain, certified, 2000, 4);
  EXPECT_GT(certified.counters().certified_states, 0u);
  EXPECT_GT(certified.counters().certified_motions, 0u);
  EXPECT_GT(certified.counters().skipped_states, 0u);
  EXPECT_LT(certified.counters().fcl_calls, plain.counters().fcl_calls);
}

// settle gives isValid's answer whenever it gives one, counts one state check and no FCL call;
// it leaves open only what FCL must decide (without a certifier: every pose in bounds).
TEST(ClearanceCertifier, SettleIsIsValidWithoutFcl) {
  const Case c = boxes();
  for (const bool triangles : {false, true}) {
    PlainAndCertified k(c, 64, triangles);
    const CollisionChecker& plain = k.plain;
    const CollisionChecker& certified = k.certified;
    Rng rng(47);
    int settled = 0, settled_invalid = 0, open = 0;
    for (int i = 0; i < 1500; ++i) {
      // A tenth of the poses a little out of bounds.
      const Vec3 p = rng.inBox(c.bounds) + (i % 10 == 0 ? Vec3(0, 0, 8.5) : Vec3::Zero());
      const Pose x{p, rng.rotation()};
      const bool valid = plain.isValid(x);
      for (const CollisionChecker* checker : {&plain, &certified}) {
        const std::uint64_t s0 = checker->counters().state_checks,
                            f0 = checker->counters().fcl_calls;
        const std::optional<bool> v = checker->settle(x);
        ASSERT_EQ(checker->counters().state_checks, s0 + 1);
        ASSERT_EQ(checker->counters().fcl_calls, f0);
        if (checker == &plain) {
          ASSERT_EQ(v.has_value(), i % 10 == 0);  // only the bounds settle without a certifier
          if (v) {
            ASSERT_FALSE(*v);
          }
          continue;
        }
        if (!v) {
          ++open;
          continue;
        }
        ASSERT_EQ(*v, valid) << i;
        ++settled;
        settled_invalid += !*v;
      }
    }
    EXPECT_GT(settled, 900);
    if (!triangles) {
      EXPECT_GT(open, 20);  // near the walls (triangle verdicts settle them all)
    }
    // Without triangle verdicts only the 150 poses out of bounds are settled invalid.
    if (triangles) {
      EXPECT_GT(settled_invalid, 150 + 20);
    } else {
      EXPECT_EQ(settled_invalid, 150);
    }
  }
}

// checkEdge answers as checkMotion between valid poses; without a certifier it makes exactly one
// FCL call fewer (the end pose's), and with one it never makes more.
TEST(ClearanceCertifier, CheckEdgeSkipsTheValidEndsCheck) {
  const Case c = boxes();
  PlainAndCertified k(c, 64, true);
  const CollisionChecker& plain = k.plain;
  const CollisionChecker& certified = k.certified;
  Rng rng(43);
  int pairs = 0, valid = 0;
  while (pairs < 400) {
    const Pose a{rng.inBox(c.bounds), rng.rotation()};
    const Pose b{(a.p + 3.0 * Vec3(rng.normal(), rng.normal(), rng.normal()))
                     .cwiseMax(c.bounds.min)
                     .cwiseMin(c.bounds.max),
                 rng.rotation()};
    if (!plain.isValid(a) || !plain.isValid(b)) continue;
    ++pairs;
    const std::uint64_t f0 = plain.counters().fcl_calls;
    const bool by_motion = plain.checkMotion(a, b);
    const std::uint64_t f1 = plain.counters().fcl_calls;
    ASSERT_EQ(plain.checkEdge(a, b), by_motion);
    ASSERT_EQ(plain.counters().fcl_calls - f1 + 1, f1 - f0);
    const std::uint64_t g0 = certified.counters().fcl_calls;
    ASSERT_EQ(certified.checkMotion(a, b), by_motion);
    const std::uint64_t g1 = certified.counters().fcl_calls;
    ASSERT_EQ(certified.checkEdge(a, b), by_motion);
    ASSERT_LE(certified.counters().fcl_calls - g1, g1 - g0);
    valid += by_motion;
  }
  EXPECT_GT(valid, 40);
  EXPECT_LT(valid, 360);
}

// States skipped because a certified neighbour's margin covers them never hide a contact:
// motions that turn while heading for a world vertex (so that many end at or just past a wall),
// motions that turn almost on the spot and motions that barely turn, at the checker's resolution
// and 10x finer, answered as FCL alone answers them.
TEST(ClearanceCertifier, SkippedStatesNeverHideAContact) {
  for (const Case& c : {boxes(), easy()}) {
    PlainAndCertified k(c, 64, true);
    const CollisionChecker& plain = k.plain;
    const CollisionChecker& certified = k.certified;
    Rng rng(17);
    int valid = 0, invalid = 0;
    for (int i = 0; i < 400; ++i) {
      const Pose a{rng.inBox(c.bounds), rng.rotation()};
      if (!plain.isValid(a)) continue;
      // One motion in three mostly turns: the rotation, not the translation, meets the wall.
      // One in three turns by less than slerp resolves (about 1e-5 rad): slerp then keeps b's
      // rotation all along, and a's reach must be taken at that rotation, not at a's.
      const Vec3 target = c.world.vertices[rng.below(c.world.vertices.size())];
      const double t = rng.uniform01() * (i % 3 == 1 ? 0.02 : 1.0);
      const Quat q = i % 3 == 2 ? Quat(a.q * Eigen::AngleAxisd(1e-5, Vec3::UnitX())).normalized()
                                : rng.rotation();
      const Pose b{a.p + t * (target - a.p), q};
      for (const double scale : {1.0, 0.1}) {
        const bool ok = plain.checkMotion(a, b, scale);
        ASSERT_EQ(ok, certified.checkMotion(a, b, scale)) << "motion " << i << " scale " << scale;
        (ok ? valid : invalid) += 1;
      }
    }
    EXPECT_GT(valid, 100);
    EXPECT_GT(invalid, 100);
    EXPECT_GT(certified.counters().skipped_states, certified.counters().state_checks / 4);
  }
}

Case cubicles() {
  const Problem pb = loadProblem(VOXPRM_DATA_DIR "/omplapp/cubicles.cfg");
  return Case{pb.robot, pb.world, pb.bounds};
}

// Triangle verdicts against FCL, in the cases where a wrong one would show: random poses, and
// poses walked toward a world vertex until FCL finds contact, with the contact boundary then
// bisected to 1e-9 of the step (the last free and the first touching pose graze the world).
// Every verdict other than kUnknown must be FCL's answer.
// A wall of many small triangles: poses near it list more than the verdicts' limits allow.
Case denseWall() {
  Case c;
  c.robot = makeBox(Vec3(-0.6, -0.2, -0.1), Vec3(0.6, 0.2, 0.1));
  const int n = 60;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) c.world.vertices.push_back(Vec3(5, 8.0 * i / n, 8.0 * j / n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const auto v = static_cast<std::uint32_t>(i * (n + 1) + j);
      c.world.triangles.push_back({v, v + 1, v + n + 1});
      c.world.triangles.push_back({v + 1, v + n + 2, v + n + 1});
    }
  c.bounds = Aabb{Vec3::Zero(), Vec3(10, 8, 8)};
  return c;
}

// expect_unknown: the world is meshed so densely near the walls that most poses there exceed
// the verdicts' limits; then only that, and agreement where there are verdicts, is asserted.
void checkTriangleVerdicts(const Case& c, int cells, int walks, bool expect_unknown = false) {
  const Se3Space space(c.bounds);
  const MeshChecker fcl(c.robot, c.world, space);
  VoxelConfig vc;
  vc.cells_longest_axis = cells;
  const auto map = std::make_shared<const VoxelMap>(buildVoxelMap(c.world, c.bounds, vc));
  const auto triangles = makeContactTriangles(c.robot, c.world, 2, 1ull << 30);
  ASSERT_NE(triangles, nullptr);
  const ClearanceCertifier cert(map, robotRadii(c.robot).circumscribed, c.world.bounds(),
                                buildSphereTree(c.robot, map->voxelSize()), triangles);
  int free_verdicts = 0, contact_verdicts = 0, grazing = 0, grazing_free = 0, unknown = 0;
  auto check = [&](const Pose& x) {
    const PoseVerdict v = cert.decide(x);
    unknown += v == PoseVerdict::kUnknown;
    const bool contact = fcl.inContact(x);
    if (v == PoseVerdict::kTrianglesFree) {
      ++free_verdicts;
      EXPECT_FALSE(contact) << "triangle verdict free, FCL contact at " << x.p.transpose();
    } else if (v == PoseVerdict::kTrianglesContact) {
      ++contact_verdicts;
      EXPECT_TRUE(contact) << "triangle verdict contact, FCL free at " << x.p.transpose();
    } else if (v == PoseVerdict::kCertified) {
      EXPECT_FALSE(contact) << "certified pose in contact at " << x.p.transpose();
    }
    return contact;
  };
  Rng rng(29);
  for (int i = 0; i < walks; ++i) {
    const Pose a{rng.inBox(c.bounds), rng.rotation()};
    check(a);
    const Vec3 target = c.world.vertices[rng.below(c.world.vertices.size())];
    double free_t = 0;
    for (int s = 1; s <= 40; ++s) {
      const double t = s / 40.0;
      if (!check(Pose{a.p + t * (target - a.p), a.q})) {
        free_t = t;
        continue;
      }
      if (fcl.inContact(a)) break;
      double lo = free_t, hi = t;  // free at lo, contact at hi
      while (hi - lo > 1e-9 / 40) {
        const double mid = 0.5 * (lo + hi);
        (fcl.inContact(Pose{a.p + mid * (target - a.p), a.q}) ? hi : lo) = mid;
      }
      const Pose last_free{a.p + lo * (target - a.p), a.q};
      check(last_free);
      grazing_free += cert.decide(last_free) == PoseVerdict::kTrianglesFree;
      check(Pose{a.p + hi * (target - a.p), a.q});
      ++grazing;
      break;
    }
  }
  // The walks reach the tight cases, and the triangle tests settle many of them both ways.
  EXPECT_GT(grazing, walks / 4);
  if (expect_unknown) {
    EXPECT_GT(unknown, walks / 10);
    return;
  }
  EXPECT_GT(free_verdicts, walks / 2);
  EXPECT_GT(contact_verdicts, walks / 4);
  // Poses a hair from contact settled free: the decisive pair survived every cull.
  EXPECT_GT(grazing_free, grazing / 4);
}

TEST(TriangleVerdicts, AreFclsAnswerInASyntheticWorld) { checkTriangleVerdicts(boxes(), 48, 600); }

// The plane culls do not depend on which way the triangles face: both meshes wound the other way.
TEST(TriangleVerdicts, AreFclsAnswerWhicheverWayTrianglesFace) {
  Case c = boxes();
  for (TriangleMesh* mesh : {&c.robot, &c.world})
    for (auto& f : mesh->triangles) std::swap(f[1], f[2]);
  checkTriangleVerdicts(c, 48, 600);
}

TEST(TriangleVerdicts, AreFclsAnswerOnEasy) { checkTriangleVerdicts(easy(), 80, 600); }

TEST(TriangleVerdicts, AreFclsAnswerOnCubicles) { checkTriangleVerdicts(cubicles(), 80, 600); }

// Near a densely meshed wall the limits are reached: those poses go to FCL (kUnknown), the rest
// are still FCL's answer.
TEST(TriangleVerdicts, DenseWallsAreLeftToFcl) {
  checkTriangleVerdicts(denseWall(), 48, 600, true);
}

TEST(TriangleVerdicts, RobotsUpToTheLimitGetThem) {
  TriangleMesh robot;
  while (robot.size() + 12 <= static_cast<std::size_t>(ClearanceCertifier::kMaxRobotTriangles))
    robot.append(makeBox(Vec3(robot.size(), 0, 0), Vec3(robot.size() + 0.5, 1, 1)));
  while (robot.size() < static_cast<std::size_t>(ClearanceCertifier::kMaxRobotTriangles))
    robot.triangles.push_back(robot.triangles.front());
  EXPECT_NE(makeContactTriangles(robot, boxes().world, 1, 1ull << 30), nullptr);
}

TEST(TriangleVerdicts, CheckerGivesTheSameAnswersWithFewerFclCalls) {
  const Case c = easy();
  PlainAndCertified k(c, 80, true);
  const CollisionChecker& plain = k.plain;
  const CollisionChecker& verdicts = k.certified;
  expectSameAnswers(c, plain, verdicts, 1500, 5);
  EXPECT_GT(verdicts.counters().triangle_checks, 1000u);
  EXPECT_LT(verdicts.counters().fcl_calls * 10, plain.counters().fcl_calls);
}

TEST(TriangleVerdicts, NoneForRobotsOfTooManyTriangles) {
  TriangleMesh robot;
  for (int i = 0; i <= ClearanceCertifier::kMaxRobotTriangles / 12; ++i)
    robot.append(makeBox(Vec3(i, 0, 0), Vec3(i + 0.5, 1, 1)));
  ASSERT_GT(robot.size(), static_cast<std::size_t>(ClearanceCertifier::kMaxRobotTriangles));
  EXPECT_EQ(makeContactTriangles(robot, boxes().world, 1, 1ull << 30), nullptr);
  EXPECT_EQ(makeContactTriangles(TriangleMesh{}, boxes().world, 1, 1ull << 30), nullptr);
}

// A sliver's computed normal can point anywhere: its plane is not used to cull (zero normal),
// while a well-shaped triangle's is its unit normal.
TEST(TriangleVerdicts, SliversGetNoPlane) {
  TriangleMesh world;
  world.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0),       Vec3(0, 1, 0),  // right angle
                    Vec3(0, 0, 0), Vec3(7.3, 1.1, 0.2), Vec3(14.6, 2.2, 0.4 + 1e-7)};  // sliver
  world.triangles = {{0, 1, 2}, {3, 4, 5}};
  const auto tri = makeContactTriangles(makeBox(Vec3::Zero(), Vec3::Ones()), world, 1, 1ull << 30);
  ASSERT_NE(tri, nullptr);
  ASSERT_EQ(tri->world_planes.size(), 2u);
  EXPECT_NEAR(tri->world_planes[0].normal.z(), 1.0, 1e-15);
  EXPECT_EQ(tri->world_planes[1].normal, Vec3::Zero());
  for (const Vec3& n : tri->robot_normals) EXPECT_NEAR(n.norm(), 1.0, 1e-12);
}

// A position that is not finite passes OMPL's bounds test (NaN compares false); the verdicts
// leave it to FCL rather than index bins with it. A rate that is not a number gives no reach.
TEST(TriangleVerdicts, NonFinitePositionsAreFcls) {
  const Case c = boxes();
  const auto cert = certifierFor(c, 48, true);
  for (const double bad : {std::nan(""), std::numeric_limits<double>::infinity()})
    EXPECT_EQ(cert->decide(Pose{Vec3(bad, 1, 1), Quat::Identity()}), PoseVerdict::kUnknown);
  double reach = 1;
  EXPECT_EQ(cert->decide(Pose{Vec3(std::nan(""), 1, 1), Quat::Identity()}, 1.0, 1.0, reach),
            PoseVerdict::kUnknown);
  EXPECT_EQ(reach, 0.0);
  // A pose far from every box: certified, and how far its proof carries depends on the rate.
  const Pose open{Vec3(5, 7.5, 4), Quat::Identity()};
  ASSERT_EQ(cert->decide(open, 1.0, 1.0, reach), PoseVerdict::kCertified);
  EXPECT_GT(reach, 0.0);
  EXPECT_LT(reach, 10.0);
  EXPECT_EQ(cert->decide(open, 0.0, 0.0, reach), PoseVerdict::kCertified);
  EXPECT_EQ(reach, std::numeric_limits<double>::infinity());  // nothing moves
  EXPECT_EQ(cert->decide(open, std::nan(""), 0.0, reach), PoseVerdict::kCertified);
  EXPECT_EQ(reach, 0.0);  // a NaN rate proves nothing beyond the pose itself
}

// Outside the grid the bound steps from the nearest grid point q: L(p) = max(|p - q|, L(q) -
// |p - q|) when the grid holds the world, and nothing is known when it does not.
TEST(ClearanceCertifier, OutsideTheGridTheBoundStepsFromTheNearestGridPoint) {
  const Case c = boxes();  // the world lies inside the bounds, hence inside the grid
  VoxelConfig vc;
  vc.cells_longest_axis = 32;
  const auto map = std::make_shared<const VoxelMap>(buildVoxelMap(c.world, c.bounds, vc));
  const ClearanceCertifier cert(map, 0.0, c.world.bounds());
  ASSERT_TRUE(cert.worldInsideGrid());
  const Aabb grid = map->grid().bounds();
  Rng rng(5);
  int certified = 0;
  for (int i = 0; i < 500; ++i) {
    // A point up to 3 m outside a random face of the grid.
    Vec3 p = rng.inBox(grid);
    const int axis = static_cast<int>(rng.below(3));
    p[axis] = rng.uniform01() < 0.5 ? grid.min[axis] - 3 * rng.uniform01() - 1e-3
                                    : grid.max[axis] + 3 * rng.uniform01() + 1e-3;
    const Vec3 q = p.cwiseMax(grid.min).cwiseMin(grid.max);
    const double out = (p - q).norm();
    ASSERT_EQ(cert.clearanceLowerBound(p), std::max(out, cert.clearanceLowerBound(q) - out));
    // A lower bound on the true distance to the boxes (exact: the nearest box corner region).
    double truth = std::numeric_limits<double>::infinity();
    for (int b = 0; b < 6; ++b) {
      const double x = 1 + 1.5 * b;
      const Aabb box{Vec3(x, 1 + 0.5 * b, 0), Vec3(x + 0.5, 3 + 0.5 * b, 8)};
      truth = std::min(truth, (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0).norm());
    }
    ASSERT_LE(cert.clearanceLowerBound(p), truth + 1e-9) << p.transpose();
    certified += cert.certifiesState(p);
  }
  EXPECT_GT(certified, 400);  // a point robot outside the grid is clear of a world inside it
  // A world reaching past the grid (its bounds say so): outside the grid nothing is known.
  Aabb wide = c.world.bounds();
  wide.extend(Vec3(-5, 4, 4));
  const ClearanceCertifier blind(map, 0.0, wide);
  EXPECT_FALSE(blind.worldInsideGrid());
  EXPECT_EQ(blind.clearanceLowerBound(Vec3(-1, 4, 4)), -1.0);
  EXPECT_FALSE(blind.certifiesState(Vec3(-1, 4, 4)));
  EXPECT_FALSE(blind.certifiesMotion(Vec3(0.5, 0.5, 0.5), Vec3(-1, 0.5, 0.5)));
}

// A rod longer than the space is wide, its reference point at one end, sticks out of the grid
// near its faces: poses whose spheres leave the grid are certified there, and none of the
// certified poses is in contact (FCL). With the reference point at a corner of the bounds and
// the rod pointing diagonally out, the rod lies outside the grid but for its first voxel, so
// every sphere holding its far tip has its centre outside too: such poses are certified only by
// the step from the nearest grid point.
TEST(ClearanceCertifier, RobotsStickingOutOfTheGridAreCertifiedSoundly) {
  Case c = boxes();
  c.robot = makeBox(Vec3(0, -0.15, -0.15), Vec3(6, 0.15, 0.15));
  const Se3Space space(c.bounds);
  const MeshChecker fcl(c.robot, c.world, space);
  const auto shared_cert = certifierFor(c, 64, false);
  const ClearanceCertifier& cert = *shared_cert;
  const Aabb grid = cert.map().grid().bounds();
  const Vec3 corners[] = {grid.min, Vec3(grid.max.x(), grid.min.y(), grid.min.z()),
                          Vec3(grid.min.x(), grid.max.y(), grid.max.z()), grid.max};
  for (const Vec3& corner : corners) {
    // +x of the rod along the outward diagonal at this corner.
    const Vec3 out = (corner - grid.center()).cwiseSign();
    const Pose x{corner.cwiseMax(c.bounds.min).cwiseMin(c.bounds.max),
                 Quat::FromTwoVectors(Vec3::UnitX(), out.normalized())};
    ASSERT_FALSE(grid.contains(x.apply(Vec3(6, 0, 0))));
    EXPECT_TRUE(cert.certifiesPose(x)) << corner.transpose();
    EXPECT_FALSE(fcl.inContact(x));
  }
  Rng rng(29);
  int certified = 0;
  for (int i = 0; i < 3000; ++i) {
    const Pose a{rng.inBox(c.bounds), rng.rotation()};
    if (!cert.certifiesPose(a)) continue;
    ++certified;
    ASSERT_FALSE(fcl.inContact(a)) << "certified pose in contact at " << a.p.transpose();
  }
  EXPECT_GT(certified, 300);
}

// A world that reaches far past the bounds: the certifier's grid holds only the part within R of
// them (ClearanceCertifier::reachableWorld), and with the bounds given, certified poses are never
// in contact with the whole world (FCL), and clearly more are certified than with a grid over the
// bounds alone; poses outside the bounds are not certified.
TEST(ClearanceCertifier, AWorldPastTheBoundsIsClippedToTheRobotsReach) {
  Case c = boxes();
  const double radius = robotRadii(c.robot).circumscribed;          // 0.64
  c.world.append(makeBox(Vec3(-40, -40, -1), Vec3(50, 50, -0.3)));  // a floor just below z = 0
  c.world.append(makeBox(Vec3(-40, 8.3, -40), Vec3(50, 9, 50)));    // a wall just past y = 8
  c.world.append(makeBox(Vec3(30, 0, 0), Vec3(31, 8, 8)));          // out of reach
  const Aabb reach = ClearanceCertifier::reachableWorld(c.world.bounds(), c.bounds, radius);
  ASSERT_FALSE(reach.empty());
  // R and a hair more (rounding of the bounds test and of the rotation).
  EXPECT_GE(reach.max.x(), c.bounds.max.x() + radius);
  EXPECT_LT(reach.max.x(), c.bounds.max.x() + radius + 1e-5);
  EXPECT_GE(reach.max.y(), c.bounds.max.y() + radius);
  EXPECT_LT(reach.max.y(), c.bounds.max.y() + radius + 1e-5);
  EXPECT_LE(reach.min.z(), -radius);
  EXPECT_GT(reach.min.z(), -radius - 1e-5);
  EXPECT_TRUE(ClearanceCertifier::reachableWorld(c.world.bounds(), Aabb{}, radius).empty());
  EXPECT_TRUE(
      ClearanceCertifier::reachableWorld(Aabb{Vec3(20, 0, 0), Vec3(21, 1, 1)}, c.bounds, radius)
          .empty());
  Aabb box = c.bounds;
  box.extend(reach.min);
  box.extend(reach.max);
  VoxelConfig vc;
  vc.cells_longest_axis = 64;
  vc.fill_solid = false;
  const auto map = std::make_shared<const VoxelMap>(buildVoxelMap(c.world, box, vc));
  const SphereTree tree = buildSphereTree(c.robot, map->voxelSize());
  const ClearanceCertifier clipped(map, radius, c.world.bounds(), tree, nullptr, c.bounds);
  const ClearanceCertifier unclipped(map, radius, c.world.bounds(), tree);
  EXPECT_TRUE(clipped.worldInsideGrid());
  EXPECT_FALSE(unclipped.worldInsideGrid());
  // The sampler's kind of map, over the bounds alone: capped by the distance to its faces.
  vc.voxel_size_m = map->voxelSize();
  const auto bounds_map = std::make_shared<const VoxelMap>(buildVoxelMap(c.world, c.bounds, vc));
  const ClearanceCertifier bounds_only(bounds_map, radius, c.world.bounds(), tree, nullptr,
                                       c.bounds);
  EXPECT_FALSE(bounds_only.worldInsideGrid());
  const Se3Space space(c.bounds);
  const MeshChecker fcl(c.robot, c.world, space);
  Rng rng(31);
  int certified = 0, only_clipped = 0, certified_motions = 0;
  for (int i = 0; i < 3000; ++i) {
    const Pose a{rng.inBox(c.bounds), rng.rotation()};
    const bool ok = clipped.certifiesPose(a);
    if (ok) {
      ++certified;
      ASSERT_FALSE(fcl.inContact(a)) << "certified pose in contact at " << a.p.transpose();
    }
    only_clipped += ok && !bounds_only.certifiesPose(a);
    Pose b{a.p + 2.0 * Vec3(rng.normal(), rng.normal(), rng.normal()).normalized(), a.q};
    b.p = b.p.cwiseMax(c.bounds.min).cwiseMin(c.bounds.max);
    if (clipped.certifiesMotion(a.p, b.p)) {
      ++certified_motions;
      ASSERT_TRUE(fcl.checkMotion(a, b, 0.05)) << a.p.transpose() << " -> " << b.p.transpose();
    }
    // Outside the bounds the grid may miss the world (the box at x = 30): never certified.
    const Pose away{Vec3(29.5, 4, 4), a.q};
    ASSERT_FALSE(clipped.certifiesPose(away));
    ASSERT_EQ(clipped.certifiedReach(away, 1, 1), -1.0);
    ASSERT_FALSE(clipped.certifiesMotion(a.p, away.p));
  }
  EXPECT_GT(certified, 1000);
  EXPECT_GT(only_clipped, 100);
  EXPECT_GT(certified_motions, 300);
}

}  // namespace
}  // namespace voxprm
