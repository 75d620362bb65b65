// LIDAR simulator: the sensor model and the Embree casting; lidar_sim.h has the model, the
// method and its cost. Correctness rests on Embree's closest-hit query (robust mode: no
// arithmetic short cuts, so a ray through a shared edge meets one of its triangles) with
// tfar = max_range; the conversion to and from Embree's float frame (the world shifted by its
// box's centre) is the only rounding, and tests/sensor/lidar_sim_test.cpp compares every ray
// with a double-precision brute-force intersection over all triangles.
#include "voxprm/sensor/lidar_sim.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"
#include "voxprm/core/parallel.h"

#if defined(__SSE2__)
#include <pmmintrin.h>
#include <xmmintrin.h>
#endif

namespace voxprm {

struct LidarSimulator::Scene {
  RTCDevice device{nullptr};
  RTCScene scene{nullptr};
  Vec3 offset{Vec3::Zero()};  // world = Embree frame + offset
  std::size_t triangles{0};
  std::atomic<std::uint64_t> rays_cast{0};

  Scene() = default;
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
  ~Scene() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace {

// Rays per chunk: the unit of work a thread takes and the length of one stream. A multiple of
// 16, so that packets never straddle two chunks.
constexpr std::uint32_t kChunk = 1024;
// Side of the square tiles of beams x azimuth steps cast together.
constexpr std::uint32_t kTile = 4;

[[noreturn]] void embreeFailed(RTCDevice device, const char* what) {
  std::ostringstream m;
  m << "Embree: " << what << " failed (error " << static_cast<int>(rtcGetDeviceError(device))
    << ")";
  throw std::runtime_error(m.str());
}

void checkModel(const LidarModel& m) {
  requireInRange("lidar beams", m.beams, IntRange{1, 4096});
  requireInRange("lidar azimuth steps", m.azimuth_steps, IntRange{1, 1 << 20});
  requireInInterval("lidar fov up (deg)", m.fov_up_deg, -90.0, 90.0);
  requireInInterval("lidar fov down (deg)", m.fov_down_deg, -90.0, m.fov_up_deg);
  requireNonNegative("lidar max range", m.max_range);
  requireNonNegative("lidar range noise sigma", m.range_noise_sigma);
  requireInRange("lidar rays (beams x azimuth steps)",
                 static_cast<std::int64_t>(m.beams) * m.azimuth_steps, IntRange{1, 1 << 26});
}

// Flush-to-zero and denormals-are-zero while a thread casts (Embree's recommendation: denormal
// operands slow its traversal down); the thread's previous mode comes back afterwards.
class FastFloatMode {
 public:
#if defined(__SSE2__)
  FastFloatMode() : saved_(_mm_getcsr()) {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  }
  ~FastFloatMode() { _mm_setcsr(saved_); }

 private:
  unsigned saved_;
#endif
 public:
  FastFloatMode(const FastFloatMode&) = delete;
  FastFloatMode& operator=(const FastFloatMode&) = delete;
};

// One ray in Embree's frame.
struct Ray {
  Eigen::Vector3f dir;
  float length;  // |dir| in float: Embree's t is in units of it
};

void setRay(RTCRayHit& rh, const Eigen::Vector3f& org, const Eigen::Vector3f& dir, float tfar) {
  rh.ray.org_x = org.x();
  rh.ray.org_y = org.y();
  rh.ray.org_z = org.z();
  rh.ray.tnear = 0.0f;
  rh.ray.dir_x = dir.x();
  rh.ray.dir_y = dir.y();
  rh.ray.dir_z = dir.z();
  rh.ray.time = 0.0f;
  rh.ray.tfar = tfar;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

void intersectPacket(const int* valid, RTCScene s, RTCIntersectContext* c, RTCRayHit8* rh) {
  rtcIntersect8(valid, s, c, rh);
}
void intersectPacket(const int* valid, RTCScene s, RTCIntersectContext* c, RTCRayHit16* rh) {
  rtcIntersect16(valid, s, c, rh);
}

// Casts rays [0, n) of a chunk in packets of N; range[i] = the hit's range or +inf.
template <class Packet, int N>
void castPackets(RTCScene scene, const Eigen::Vector3f& org, const Ray* rays, std::uint32_t n,
                 float tfar, float* range) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  Packet p;
  alignas(64) int valid[N];
  for (std::uint32_t b = 0; b < n; b += N) {
    const std::uint32_t m = std::min<std::uint32_t>(N, n - b);
    for (int i = 0; i < N; ++i) {
      const bool live = static_cast<std::uint32_t>(i) < m;
      valid[i] = live ? -1 : 0;
      const Eigen::Vector3f& d = live ? rays[b + i].dir : rays[b].dir;
      p.ray.org_x[i] = org.x();
      p.ray.org_y[i] = org.y();
      p.ray.org_z[i] = org.z();
      p.ray.tnear[i] = 0.0f;
      p.ray.dir_x[i] = d.x();
      p.ray.dir_y[i] = d.y();
      p.ray.dir_z[i] = d.z();
      p.ray.time[i] = 0.0f;
      p.ray.tfar[i] = tfar;
      p.ray.mask[i] = 0xFFFFFFFFu;
      p.ray.id[i] = 0;
      p.ray.flags[i] = 0;
      p.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      p.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    intersectPacket(valid, scene, &context, &p);
    for (std::uint32_t i = 0; i < m; ++i)
      range[b + i] = p.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID
                         ? std::numeric_limits<float>::infinity()
                         : p.ray.tfar[i] * rays[b + i].length;
  }
}

void castStream(RTCScene scene, const Eigen::Vector3f& org, const Ray* rays, std::uint32_t n,
                float tfar, float* range, std::vector<RTCRayHit>& stream) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  stream.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) setRay(stream[i], org, rays[i].dir, tfar);
  rtcIntersect1M(scene, &context, stream.data(), n, sizeof(RTCRayHit));
  for (std::uint32_t i = 0; i < n; ++i)
    range[i] = stream[i].hit.geomID == RTC_INVALID_GEOMETRY_ID
                   ? std::numeric_limits<float>::infinity()
                   : stream[i].ray.tfar * rays[i].length;
}

void castSingle(RTCScene scene, const Eigen::Vector3f& org, const Ray* rays, std::uint32_t n,
                float tfar, float* range) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  for (std::uint32_t i = 0; i < n; ++i) {
    setRay(rh, org, rays[i].dir, tfar);
    rtcIntersect1(scene, &context, &rh);
    range[i] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? std::numeric_limits<float>::infinity()
                                                        : rh.ray.tfar * rays[i].length;
  }
}

}  // namespace

LidarSimulator::LidarSimulator(const TriangleMesh& world, const LidarModel& model,
                               const LidarCasting& casting)
    : model_(model), casting_(casting), scene_(std::make_unique<Scene>()) {
  checkModel(model_);
  const Aabb box = world.bounds();
  if (model_.max_range == 0.0) {
    if (world.empty())
      throw InputError("lidar max range: must be given (> 0) for an empty world, got 0");
    model_.max_range = box.extent().norm();
    if (!(model_.max_range > 0.0))
      throw InputError("lidar max range: must be given (> 0) for a world of zero extent, got 0");
  }

  // The model's ray directions, in firing order.
  directions_.resize(static_cast<std::size_t>(model_.beams) * model_.azimuth_steps);
  for (std::uint32_t a = 0; a < model_.azimuth_steps; ++a) {
    const double az = azimuth(a);
    for (std::uint32_t b = 0; b < model_.beams; ++b) {
      const double el = elevation(b);
      directions_[static_cast<std::size_t>(a) * model_.beams + b] =
          Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    }
  }

  // Cast order: tiles of kTile beams x kTile azimuth steps, one packet of 16 each.
  order_.reserve(directions_.size());
  for (std::uint32_t a0 = 0; a0 < model_.azimuth_steps; a0 += kTile)
    for (std::uint32_t b0 = 0; b0 < model_.beams; b0 += kTile)
      for (std::uint32_t a = a0; a < std::min(a0 + kTile, model_.azimuth_steps); ++a)
        for (std::uint32_t b = b0; b < std::min(b0 + kTile, model_.beams); ++b)
          order_.push_back(a * model_.beams + b);

  Scene& s = *scene_;
  s.device = rtcNewDevice(nullptr);
  if (!s.device) embreeFailed(nullptr, "rtcNewDevice");
  s.scene = rtcNewScene(s.device);
  if (!s.scene) embreeFailed(s.device, "rtcNewScene");
  rtcSetSceneFlags(s.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(s.scene, RTC_BUILD_QUALITY_HIGH);
  if (!world.empty()) {
    VOXPRM_DEMAND(world.vertices.size() <= std::numeric_limits<std::uint32_t>::max(),
                  "too many vertices for Embree's 32-bit indices");
    s.offset = box.center();
    s.triangles = world.size();
    RTCGeometry geometry = rtcNewGeometry(s.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    if (!geometry) embreeFailed(s.device, "rtcNewGeometry");
    rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
    // Embree pads buffers it allocates itself (a vertex may be read with a 16-byte load).
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                          world.vertices.size()));
    auto* f = static_cast<std::uint32_t*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(std::uint32_t), world.triangles.size()));
    if (!v || !f) {
      rtcReleaseGeometry(geometry);
      embreeFailed(s.device, "rtcSetNewGeometryBuffer");
    }
    for (std::size_t i = 0; i < world.vertices.size(); ++i) {
      const Vec3 p = world.vertices[i] - s.offset;
      for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(p[k]);
    }
    for (std::size_t t = 0; t < world.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) f[3 * t + k] = world.triangles[t][k];
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(s.scene, geometry);
    rtcReleaseGeometry(geometry);  // the scene holds it
  }
  rtcCommitScene(s.scene);
  if (rtcGetDeviceError(s.device) != RTC_ERROR_NONE) embreeFailed(s.device, "building the scene");
}

LidarSimulator::~LidarSimulator() = default;
LidarSimulator::LidarSimulator(LidarSimulator&&) noexcept = default;
LidarSimulator& LidarSimulator::operator=(LidarSimulator&&) noexcept = default;

double LidarSimulator::elevation(std::uint32_t beam) const {
  const double down = model_.fov_down_deg, up = model_.fov_up_deg;
  const double deg =
      model_.beams == 1 ? 0.5 * (down + up) : down + (up - down) * beam / (model_.beams - 1);
  return deg * (std::numbers::pi / 180.0);
}

double LidarSimulator::azimuth(std::uint32_t step) const {
  return 2.0 * std::numbers::pi * step / model_.azimuth_steps;
}

std::uint64_t LidarSimulator::raysCast() const {
  return scene_->rays_cast.load(std::memory_order_relaxed);
}

std::size_t LidarSimulator::triangles() const { return scene_->triangles; }

LidarScan LidarSimulator::scan(const Pose& sensor_in_world, Rng& rng) const {
  const double qn = sensor_in_world.q.norm();
  if (!sensor_in_world.p.allFinite() || !(qn > 0.0 && std::isfinite(qn)))
    throw InputError("lidar pose: must have a finite position and a finite non-zero quaternion");
  const std::uint32_t n = rayCount();
  const Scene& s = *scene_;
  const Eigen::Vector3f org = (sensor_in_world.p - s.offset).cast<float>();
  const Eigen::Matrix3d rot = sensor_in_world.q.normalized().toRotationMatrix();
  const auto tfar = static_cast<float>(model_.max_range);
  const unsigned threads = resolveThreads(casting_.threads);

  std::vector<float> range(n);
  std::vector<std::vector<RTCRayHit>> streams(threads);
  parallelChunks(n, threads, kChunk, [&](std::size_t begin, std::size_t end, unsigned t) {
    const FastFloatMode mode;
    std::vector<Ray> rays(kChunk);
    std::vector<float> found(kChunk);
    // parallelChunks hands one thread all of [0, n) at once; cut it into the same chunks.
    for (auto b = static_cast<std::uint32_t>(begin); b < end; b += kChunk) {
      const std::uint32_t m = std::min<std::uint32_t>(kChunk, static_cast<std::uint32_t>(end) - b);
      for (std::uint32_t i = 0; i < m; ++i) {
        rays[i].dir = (rot * directions_[order_[b + i]]).cast<float>();
        rays[i].length = rays[i].dir.norm();
      }
      float* out = found.data();
      switch (casting_.query) {
        case RayQuery::kSingle:
          castSingle(s.scene, org, rays.data(), m, tfar, out);
          break;
        case RayQuery::kStream:
          castStream(s.scene, org, rays.data(), m, tfar, out, streams[t]);
          break;
        case RayQuery::kPacket8:
          castPackets<RTCRayHit8, 8>(s.scene, org, rays.data(), m, tfar, out);
          break;
        case RayQuery::kPacket16:
          castPackets<RTCRayHit16, 16>(s.scene, org, rays.data(), m, tfar, out);
          break;
      }
      for (std::uint32_t i = 0; i < m; ++i) range[order_[b + i]] = found[i];
    }
  });
  scene_->rays_cast.fetch_add(n, std::memory_order_relaxed);

  // Noise and output in ray order, on this thread: the generator's draws do not depend on the
  // partition.
  LidarScan out;
  const double sigma = model_.range_noise_sigma;
  std::size_t emitted = 0;
  for (std::uint32_t r = 0; r < n; ++r)
    emitted += std::isfinite(range[r]) || model_.no_return_markers ? 1 : 0;
  out.points.reserve(emitted);
  out.rays.reserve(emitted);
  out.returned.reserve(emitted);
  for (std::uint32_t r = 0; r < n; ++r) {
    if (std::isfinite(range[r])) {
      double measured = range[r];
      if (sigma > 0.0) measured = std::max(0.0, measured + sigma * rng.normal());
      out.points.push_back((directions_[r] * measured).cast<float>());
      out.rays.push_back(r);
      out.returned.push_back(1);
      ++out.returns;
    } else if (model_.no_return_markers) {
      out.points.push_back((directions_[r] * model_.max_range).cast<float>());
      out.rays.push_back(r);
      out.returned.push_back(0);
    }
  }
  return out;
}

}  // namespace voxprm
