// LidarSimulator: every ray of seeded random scans in Twistycool's world against a brute-force
// double-precision ray-triangle intersection over all triangles (Moller-Trumbore), for every
// query kind and a short max range; a box around the sensor with closed-form ranges; the model's
// beam directions; seeded noise (determinism and its statistics); the thread count and
// concurrent callers not changing a scan; no-return markers; input errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <thread>
#include <vector>

#include "voxprm/core/error.h"
#include "voxprm/core/rng.h"
#include "voxprm/problem/problem.h"
#include "voxprm/sensor/lidar_sim.h"

namespace voxprm {
namespace {

const std::filesystem::path kData = VOXPRM_DATA_DIR "/omplapp";

const Problem& twistycool() {
  static const Problem pb = loadProblem(kData / "Twistycool.cfg");
  return pb;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Brute force: every triangle's intersection with the ray, in double, with a geometric
/// tolerance `delta` (world units) for hits near a triangle's edges and a range tolerance.
class RayOracle {
 public:
  RayOracle(const TriangleMesh& world, double delta) : delta_(delta) {
    for (std::size_t t = 0; t < world.size(); ++t) {
      const auto c = world.corners(t);
      Tri tri{c[0], c[1] - c[0], c[2] - c[0], {}, {}};
      const Vec3 n = tri.e1.cross(tri.e2);
      const double area2 = n.norm();  // twice the area
      tri.normal = n / area2;
      // Heights over the edges opposite corner 0, 1, 2: a barycentric coordinate times its
      // height is the distance from the hit to that edge's line.
      tri.height = {area2 / (c[2] - c[1]).norm(), area2 / (c[2] - c[0]).norm(),
                    area2 / (c[1] - c[0]).norm()};
      tris_.push_back(tri);
    }
  }

  struct Answer {
    /// Nearest hit at least delta inside a triangle (inf: none within max_range - tol).
    double strict{kInf};
    double strict_tol{0.0};
    /// Hits at most delta outside a triangle: (range, tolerance) of each.
    std::vector<std::pair<double, double>> loose;
  };

  /// The ray o + t d (d unit), hits with 0 <= t <= max_range.
  [[nodiscard]] Answer cast(const Vec3& o, const Vec3& d, double max_range) const {
    Answer a;
    for (const Tri& tri : tris_) {
      const Vec3 p = d.cross(tri.e2);
      const double det = tri.e1.dot(p);
      if (det == 0.0) continue;
      const Vec3 s = o - tri.a;
      const double u = s.dot(p) / det;
      const Vec3 q = s.cross(tri.e1);
      const double v = d.dot(q) / det;
      const double t = tri.e2.dot(q) / det;
      const double margin =
          std::min({(1.0 - u - v) * tri.height[0], u * tri.height[1], v * tri.height[2]});
      // An error of delta across the plane moves the hit by delta / cos along the ray.
      const double cosine = std::max(std::abs(tri.normal.dot(d)), 1e-3);
      const double tol = delta_ / cosine + 1e-6 * t;
      if (margin >= -delta_ && t >= -tol && t <= max_range + tol) a.loose.emplace_back(t, tol);
      if (margin >= delta_ && t >= tol && t <= max_range - tol && t < a.strict) {
        a.strict = t;
        a.strict_tol = tol;
      }
    }
    return a;
  }

  /// Whether a measured range r (inf: no return) agrees with the answer.
  [[nodiscard]] static bool agrees(const Answer& a, double r) {
    if (!std::isfinite(r)) return !std::isfinite(a.strict);
    if (r > a.strict + a.strict_tol) return false;  // something clearly nearer was missed
    return std::any_of(a.loose.begin(), a.loose.end(),
                       [&](const auto& h) { return std::abs(r - h.first) <= h.second; });
  }

 private:
  struct Tri {
    Vec3 a, e1, e2, normal;
    std::array<double, 3> height;
  };
  std::vector<Tri> tris_;
  double delta_;
};

/// Range of each ray of a scan (inf where nothing came back), from its points.
std::vector<double> rangesByRay(const LidarScan& scan, std::uint32_t rays) {
  std::vector<double> r(rays, kInf);
  for (std::size_t i = 0; i < scan.points.size(); ++i)
    if (scan.returned[i]) r[scan.rays[i]] = scan.points[i].cast<double>().norm();
  return r;
}

std::vector<Pose> randomPoses(const Aabb& box, std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Pose> poses(n);
  for (Pose& x : poses) x = Pose{rng.inBox(box), rng.rotation()};
  return poses;
}

struct OracleReport {
  std::size_t rays{0}, returns{0}, oracle_hits{0}, disagreements{0};
};

OracleReport compareWithOracle(const LidarSimulator& sim, const RayOracle& oracle,
                               const std::vector<RayOracle::Answer>& answers,
                               const LidarScan& scan) {
  OracleReport rep;
  const auto ranges = rangesByRay(scan, sim.rayCount());
  for (std::uint32_t r = 0; r < sim.rayCount(); ++r) {
    ++rep.rays;
    rep.returns += std::isfinite(ranges[r]);
    rep.oracle_hits += std::isfinite(answers[r].strict);
    if (!oracle.agrees(answers[r], ranges[r])) {
      if (rep.disagreements < 5)
        ADD_FAILURE() << "ray " << r << ": simulator " << ranges[r] << ", oracle's nearest "
                      << answers[r].strict << " (" << answers[r].loose.size()
                      << " hits within the tolerance)";
      ++rep.disagreements;
    }
  }
  return rep;
}

// The heart of it: for seeded random poses in Twistycool's volume, each query kind's every
// ray agrees with the brute-force intersection: a returned range is a triangle's intersection
// with nothing clearly nearer, and a ray with no return meets no triangle within range.
TEST(LidarSimulator, EveryRayMatchesBruteForceIntersectionForEachQueryKind) {
  const Problem& pb = twistycool();
  LidarModel model;
  model.beams = 15;  // partial tiles of 4 x 4 rays in both directions
  model.azimuth_steps = 362;
  const RayOracle oracle(pb.world, 5e-7 * pb.world.bounds().extent().norm());
  std::vector<LidarSimulator> sims;
  for (const RayQuery q :
       {RayQuery::kSingle, RayQuery::kStream, RayQuery::kPacket8, RayQuery::kPacket16})
    sims.emplace_back(pb.world, model, LidarCasting{1, q});
  std::size_t returns = 0, rays = 0;
  for (const Pose& x : randomPoses(pb.bounds, 6, 11)) {
    const LidarSimulator& s0 = sims.front();
    std::vector<RayOracle::Answer> answers(s0.rayCount());
    for (std::uint32_t r = 0; r < s0.rayCount(); ++r)
      answers[r] = oracle.cast(x.p, x.q * s0.direction(r), s0.model().max_range);
    for (const LidarSimulator& sim : sims) {
      Rng rng(1);
      const OracleReport rep = compareWithOracle(sim, oracle, answers, sim.scan(x, rng));
      EXPECT_EQ(rep.disagreements, 0u) << "query kind " << static_cast<int>(sim.casting().query);
      returns += rep.returns;
      rays += rep.rays;
    }
  }
  // Inside the walls' box most rays come back; a test of the test that scans are not empty.
  EXPECT_GT(returns, rays / 4);
}

TEST(LidarSimulator, ShortMaxRangeDropsExactlyTheFartherHits) {
  const Problem& pb = twistycool();
  LidarModel model;
  model.azimuth_steps = 512;
  model.max_range = 60.0;
  const LidarSimulator sim(pb.world, model);
  const RayOracle oracle(pb.world, 5e-7 * pb.world.bounds().extent().norm());
  std::size_t returns = 0, misses_in_range = 0;
  for (const Pose& x : randomPoses(pb.bounds, 3, 12)) {
    std::vector<RayOracle::Answer> answers(sim.rayCount());
    std::vector<RayOracle::Answer> unlimited(sim.rayCount());
    for (std::uint32_t r = 0; r < sim.rayCount(); ++r) {
      answers[r] = oracle.cast(x.p, x.q * sim.direction(r), 60.0);
      unlimited[r] = oracle.cast(x.p, x.q * sim.direction(r), kInf);
      misses_in_range += std::isfinite(unlimited[r].strict) && !std::isfinite(answers[r].strict);
    }
    Rng rng(1);
    const LidarScan scan = sim.scan(x, rng);
    const OracleReport rep = compareWithOracle(sim, oracle, answers, scan);
    EXPECT_EQ(rep.disagreements, 0u);
    returns += rep.returns;
    for (const Vec3f& p : scan.points) EXPECT_LE(p.norm(), 60.0 * (1 + 1e-6));
  }
  EXPECT_GT(returns, 0u);
  EXPECT_GT(misses_in_range, 0u);  // the limit did cut hits that exist farther away
}

// Closed form: from inside a box, the ray along unit d meets it at min_i half_i / |d_i| (the
// sensor at the box's centre). Also the default max range: the box's diagonal.
TEST(LidarSimulator, RangesInsideABoxEqualTheClosedForm) {
  const Vec3 half(10.0, 20.0, 5.0), centre(100.0, -50.0, 30.0);
  const TriangleMesh box = makeBox(centre - half, centre + half);
  const LidarSimulator sim(box, LidarModel{});
  EXPECT_DOUBLE_EQ(sim.model().max_range, (2 * half).norm());
  for (const Quat& q : {Quat::Identity(), Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized())),
                        Rng(5).rotation()}) {
    Rng rng(1);
    const LidarScan scan = sim.scan(Pose{centre, q}, rng);
    ASSERT_EQ(scan.points.size(), sim.rayCount());  // a closed box: every ray comes back
    double worst = 0.0;
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      const Vec3 d = q * sim.direction(scan.rays[i]);
      double expected = kInf;
      for (int k = 0; k < 3; ++k)
        if (d[k] != 0.0) expected = std::min(expected, half[k] / std::abs(d[k]));
      worst = std::max(worst, std::abs(scan.points[i].cast<double>().norm() - expected) / expected);
    }
    EXPECT_LT(worst, 1e-5);
  }
}

TEST(LidarSimulator, BeamDirectionsFollowTheModel) {
  LidarModel model;  // 32 beams, +15 / -25 deg, 1024 steps
  const LidarSimulator sim(makeBox(Vec3::Constant(-1), Vec3::Constant(1)), model);
  const double deg = std::numbers::pi / 180.0;
  ASSERT_EQ(sim.rayCount(), 32u * 1024u);
  EXPECT_NEAR(sim.elevation(0), -25 * deg, 1e-15);
  EXPECT_NEAR(sim.elevation(31), 15 * deg, 1e-15);
  for (std::uint32_t b = 1; b < 32; ++b)
    EXPECT_NEAR(sim.elevation(b) - sim.elevation(b - 1), 40.0 / 31 * deg, 1e-12);
  for (std::uint32_t a = 0; a < 1024; ++a) {
    EXPECT_NEAR(sim.azimuth(a), 2 * std::numbers::pi * a / 1024, 1e-15);
    for (std::uint32_t b = 0; b < 32; ++b) {
      const Vec3& d = sim.direction(a * 32 + b);
      ASSERT_NEAR(d.norm(), 1.0, 1e-12);
      ASSERT_NEAR(std::asin(d.z()), sim.elevation(b), 1e-9);
      // Azimuth counter-clockwise from +x (forward) towards +y (left).
      double az = std::atan2(d.y(), d.x());
      if (az < -1e-12) az += 2 * std::numbers::pi;
      ASSERT_NEAR(az, sim.azimuth(a), 1e-9) << a << " " << b;
    }
  }
  // Step 256 of 1024 is a quarter turn: straight left, at the beam's elevation.
  const Vec3& left = sim.direction(256 * 32 + 31);
  EXPECT_NEAR(left.x(), 0.0, 1e-12);
  EXPECT_NEAR(left.y(), std::cos(15 * deg), 1e-12);
  EXPECT_NEAR(left.z(), std::sin(15 * deg), 1e-12);

  LidarModel one;
  one.beams = 1;
  EXPECT_NEAR(LidarSimulator(makeBox(Vec3::Constant(-1), Vec3::Constant(1)), one).elevation(0),
              -5 * deg, 1e-15);

  // Every point of a scan lies along its ray's direction, in the sensor frame.
  Rng rng(3);
  const Pose x{Vec3(0.1, -0.2, 0.3), Rng(9).rotation()};
  const LidarScan scan = sim.scan(x, rng);
  ASSERT_FALSE(scan.points.empty());
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    ASSERT_LT(i == 0 ? -1 : static_cast<std::int64_t>(scan.rays[i - 1]),
              static_cast<std::int64_t>(scan.rays[i]));  // firing order
    const Vec3 p = scan.points[i].cast<double>();
    ASSERT_LT((p.normalized() - sim.direction(scan.rays[i])).norm(), 1e-6);
  }
}

TEST(LidarSimulator, SameSeedSameScanAndDifferentSeedDifferentNoise) {
  const Problem& pb = twistycool();
  LidarModel model;
  model.azimuth_steps = 256;
  model.range_noise_sigma = 0.5;
  const LidarSimulator sim(pb.world, model);
  const Pose x{pb.start.p, Rng(2).rotation()};
  Rng a(42), b(42), c(43);
  const LidarScan sa = sim.scan(x, a), sb = sim.scan(x, b), sc = sim.scan(x, c);
  ASSERT_GT(sa.returns, 1000u);
  EXPECT_EQ(sa.points, sb.points);
  EXPECT_EQ(sa.rays, sb.rays);
  ASSERT_EQ(sa.rays, sc.rays);  // which rays return does not depend on the noise
  std::size_t differ = 0;
  for (std::size_t i = 0; i < sa.points.size(); ++i) differ += sa.points[i] != sc.points[i];
  EXPECT_GT(differ, sa.points.size() * 99 / 100);
  // The next scan from the same generator gets fresh noise.
  const LidarScan sa2 = sim.scan(x, a);
  EXPECT_NE(sa.points, sa2.points);

  // Without noise the generator is not touched.
  LidarModel exact = model;
  exact.range_noise_sigma = 0.0;
  Rng d(42);
  (void)LidarSimulator(pb.world, exact).scan(x, d);
  EXPECT_EQ(d.next(), Rng(42).next());
}

TEST(LidarSimulator, RangeNoiseHasMeanZeroAndTheGivenDeviation) {
  const Problem& pb = twistycool();
  LidarModel exact;
  const double sigma = 0.25;
  LidarModel noisy = exact;
  noisy.range_noise_sigma = sigma;
  const LidarSimulator s0(pb.world, exact), s1(pb.world, noisy);
  double sum = 0.0, sum2 = 0.0;
  std::size_t n = 0, beyond3 = 0;
  for (const Pose& x : randomPoses(pb.bounds, 4, 21)) {
    Rng r0(1), r1(77);
    const LidarScan a = s0.scan(x, r0), b = s1.scan(x, r1);
    ASSERT_EQ(a.rays, b.rays);
    for (std::size_t i = 0; i < a.points.size(); ++i) {
      const double truth = a.points[i].cast<double>().norm();
      if (truth < 10 * sigma) continue;  // the clamp at 0 would bias the statistics
      const double e = b.points[i].cast<double>().norm() - truth;
      sum += e;
      sum2 += e * e;
      beyond3 += std::abs(e) > 3 * sigma;
      ++n;
    }
  }
  ASSERT_GT(n, 50000u);
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_LT(std::abs(mean), 5 * sigma / std::sqrt(static_cast<double>(n)));
  EXPECT_NEAR(sd, sigma, 0.03 * sigma);
  // A normal deviate is beyond 3 sigma with probability 0.27 %.
  EXPECT_NEAR(static_cast<double>(beyond3) / n, 0.0027, 0.0015);
}

TEST(LidarSimulator, ThreadCountAndQueryBatchingDoNotChangeTheScan) {
  const Problem& pb = twistycool();
  LidarModel model;
  model.azimuth_steps = 701;  // partial tiles, a short last chunk and packet
  model.beams = 27;
  model.range_noise_sigma = 0.1;
  const LidarSimulator one(pb.world, model, {1, RayQuery::kStream});
  for (const Pose& x : randomPoses(pb.bounds, 3, 31)) {
    Rng r(5);
    const LidarScan ref = one.scan(x, r);
    for (const unsigned threads : {2u, 3u, 0u}) {
      const LidarSimulator sim(pb.world, model, {threads, RayQuery::kStream});
      Rng rt(5);
      const LidarScan s = sim.scan(x, rt);
      EXPECT_EQ(s.rays, ref.rays) << threads;
      EXPECT_EQ(s.points, ref.points) << threads;
    }
  }
  // The other query kinds, on 2 threads, equal their own 1-thread scans.
  for (const RayQuery q : {RayQuery::kSingle, RayQuery::kPacket8, RayQuery::kPacket16}) {
    const LidarSimulator a(pb.world, model, {1, q}), b(pb.world, model, {2, q});
    const Pose x = randomPoses(pb.bounds, 1, 32).front();
    Rng ra(6), rb(6);
    EXPECT_EQ(a.scan(x, ra).points, b.scan(x, rb).points) << static_cast<int>(q);
  }
}

TEST(LidarSimulator, ConcurrentScansEqualSerialOnesAndRaysAreCounted) {
  const Problem& pb = twistycool();
  LidarModel model;
  model.azimuth_steps = 512;
  model.range_noise_sigma = 0.1;
  const LidarSimulator sim(pb.world, model, {2, RayQuery::kStream});
  const auto poses = randomPoses(pb.bounds, 4, 41);
  std::vector<LidarScan> serial, parallel(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    Rng r(100 + i);
    serial.push_back(sim.scan(poses[i], r));
  }
  std::vector<std::thread> pool;
  for (std::size_t i = 0; i < poses.size(); ++i)
    pool.emplace_back([&, i] {
      Rng r(100 + i);
      parallel[i] = sim.scan(poses[i], r);
    });
  for (auto& t : pool) t.join();
  for (std::size_t i = 0; i < poses.size(); ++i) EXPECT_EQ(parallel[i].points, serial[i].points);
  EXPECT_EQ(sim.raysCast(), 2 * poses.size() * sim.rayCount());
}

TEST(LidarSimulator, NoReturnMarkersFillTheMissedRaysAtMaxRange) {
  // Half a box (no top, no +x wall): some rays leave.
  TriangleMesh open;
  const TriangleMesh box = makeBox(Vec3(-5, -5, -5), Vec3(5, 5, 5));
  for (std::size_t t = 0; t < box.size(); ++t) {
    const auto c = box.corners(t);
    const Vec3 mid = (c[0] + c[1] + c[2]) / 3;
    if (mid.z() > 4.9 || mid.x() > 4.9) continue;
    TriangleMesh tri;
    tri.vertices = {c[0], c[1], c[2]};
    tri.triangles = {{0, 1, 2}};
    open.append(tri);
  }
  LidarModel model;
  model.azimuth_steps = 128;
  const LidarSimulator plain(open, model);
  model.no_return_markers = true;
  const LidarSimulator marked(open, model);
  Rng r0(1), r1(1);
  const Pose x{Vec3(0.5, 0.2, -0.3), Quat::Identity()};
  const LidarScan a = plain.scan(x, r0), b = marked.scan(x, r1);
  ASSERT_GT(a.returns, 0u);
  ASSERT_LT(a.returns, plain.rayCount());
  ASSERT_EQ(b.points.size(), marked.rayCount());
  EXPECT_EQ(b.returns, a.returns);
  std::size_t k = 0;
  for (std::uint32_t r = 0; r < marked.rayCount(); ++r) {
    ASSERT_EQ(b.rays[r], r);
    if (b.returned[r]) {
      ASSERT_EQ(a.rays[k], r);
      EXPECT_EQ(b.points[r], a.points[k]);
      ++k;
    } else {
      const Vec3 expected = marked.direction(r) * marked.model().max_range;
      EXPECT_LT((b.points[r].cast<double>() - expected).norm(), 1e-5 * expected.norm());
      // A marker's beam leaves through the open top or the open +x side.
      const Vec3& d = marked.direction(r);
      EXPECT_TRUE(d.z() > 0 || d.x() > 0);
    }
  }
  EXPECT_EQ(k, a.returns);
  for (const auto f : a.returned) EXPECT_EQ(f, 1);
}

TEST(LidarSimulator, RefusesBadModelsAndPosesAndHandlesAnEmptyWorld) {
  const TriangleMesh box = makeBox(Vec3::Constant(-1), Vec3::Constant(1));
  auto refused = [&](auto change) {
    LidarModel m;
    change(m);
    EXPECT_THROW(LidarSimulator(box, m), InputError);
  };
  refused([](LidarModel& m) { m.beams = 0; });
  refused([](LidarModel& m) { m.azimuth_steps = 0; });
  refused([](LidarModel& m) { m.fov_up_deg = 91; });
  refused([](LidarModel& m) { m.fov_down_deg = 20; });  // above fov_up
  refused([](LidarModel& m) { m.fov_down_deg = std::nan(""); });
  refused([](LidarModel& m) { m.max_range = -1; });
  refused([](LidarModel& m) { m.max_range = kInf; });
  refused([](LidarModel& m) { m.range_noise_sigma = -0.1; });
  EXPECT_THROW(LidarSimulator(TriangleMesh{}, LidarModel{}), InputError);

  Rng r(1);
  const LidarSimulator sim(box, LidarModel{});
  EXPECT_THROW((void)sim.scan(Pose{Vec3(std::nan(""), 0, 0), Quat::Identity()}, r), InputError);
  EXPECT_THROW((void)sim.scan(Pose{Vec3::Zero(), Quat(0, 0, 0, 0)}, r), InputError);
  EXPECT_THROW((void)sim.scan(Pose{Vec3::Zero(), Quat(kInf, 0, 0, 0)}, r), InputError);
  EXPECT_EQ(sim.raysCast(), 0u);

  LidarModel m;
  m.max_range = 10;
  m.no_return_markers = true;
  const LidarSimulator empty(TriangleMesh{}, m);
  Rng rng(1);
  const LidarScan s = empty.scan(Pose{}, rng);
  EXPECT_EQ(s.returns, 0u);
  EXPECT_EQ(s.points.size(), empty.rayCount());
  EXPECT_EQ(empty.triangles(), 0u);
}

}  // namespace
}  // namespace voxprm
