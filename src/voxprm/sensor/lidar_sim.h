#pragma once
// A spinning multi-beam LIDAR simulated by casting its rays through the world mesh with Embree.
//
// Sensor frame: x forward, y left, z up (right-handed). The sensor has `beams` lasers stacked
// in elevation and fires all of them at each of `azimuth_steps` evenly spaced azimuths of one
// revolution. Beam b (0 = lowest) has elevation fov_down + b (fov_up - fov_down) / (beams - 1)
// (both ends included; one beam looks at the middle of the field of view). Azimuth step a is at
// 2 pi a / azimuth_steps, counter-clockwise seen from +z, step 0 along +x. Ray a * beams + b
// (firing order: the azimuths in turn, the beams bottom-up within one) has the unit direction
// (cos e cos az, cos e sin az, sin e). A scan is taken at one pose: the whole revolution sees the
// world from the same place (no motion during the sweep, so no de-skew is needed).
//
// A ray returns when it meets a triangle (either side) at a range r <= max_range (to float
// rounding); the nearest such meeting is the one returned. That is Embree's closest-hit query
// with tfar = max_range, exact up to the float rounding of the scene and the rays; in robust
// mode a ray through an edge shared by two triangles meets one of them (no leaks through a
// closed surface). With range noise sigma > 0 the measured range is max(0, r + sigma n), n a
// standard normal deviate drawn from the caller's generator, one per return in ray order (none
// when sigma is 0), so a scan is a function of the pose and the generator's state alone,
// whatever the thread count. The measured point is the beam direction times the measured range,
// in the sensor frame.
//
// Casting. The world is put in one Embree 3 scene (one triangle geometry, robust and
// high-quality build, vertices in float relative to the world box's centre so that float
// coordinates stay small), built once in the constructor. Rays are cast in tiles of 4 beams x 4
// azimuth steps: rays that share the origin and differ by a few degrees in direction walk the
// BVH together (1.45x the rays per second of packets of 16 beams of one azimuth on Apartment).
// Tiles are grouped into fixed chunks of 1024 rays, the unit a thread takes, and by default a
// chunk goes to Embree as one coherent stream (rtcIntersect1M), which Embree traces in packets;
// packets of 16 handed over directly (rtcIntersect16: a tile each) are as fast on this
// machine's AVX-512, single rays 3.4x slower (docs/benchmarks.md, "LIDAR simulator", has the
// rays per second of each). Chunks and packets hold the same rays whatever the thread count, and
// each ray's result goes to its own slot. Cost of a scan: O(rays x log(triangles)) ray-BVH steps,
// split over the threads by chunk, then O(rays) on the calling thread for the noise and the
// output, in ray order.
#include <cstdint>
#include <memory>
#include <vector>

#include "voxprm/core/rng.h"
#include "voxprm/core/types.h"
#include "voxprm/geometry/mesh.h"

namespace voxprm {

/// The physical sensor.
struct LidarModel {
  std::uint32_t beams{32};
  double fov_up_deg{15.0};     ///< elevation of the top beam
  double fov_down_deg{-25.0};  ///< elevation of the bottom beam
  std::uint32_t azimuth_steps{1024};
  /// Longest range that returns. 0: the world's bounding-box diagonal, so that a sensor inside
  /// the world's box sees every surface in its line of sight.
  double max_range{0.0};
  /// Standard deviation of the Gaussian range noise, in the world's units (0: exact ranges).
  double range_noise_sigma{0.0};
  /// Also emit one point per ray that does not return, at max_range along its beam, marked
  /// LidarScan::returned = 0 (a consumer can clear free space along it).
  bool no_return_markers{false};
};

/// How rays are handed to Embree; every kind gives the same ranges up to float rounding.
enum class RayQuery : std::uint8_t {
  kSingle,    ///< rtcIntersect1, one ray at a time
  kStream,    ///< rtcIntersect1M, a chunk's rays as one coherent stream (the default)
  kPacket8,   ///< rtcIntersect8, half a tile a packet
  kPacket16,  ///< rtcIntersect16, one tile a packet
};

/// Computation settings: the thread count does not change a scan, the query kind only by float
/// rounding.
struct LidarCasting {
  unsigned threads{1};  ///< 0: all hardware threads
  RayQuery query{RayQuery::kStream};
};

/// One scan, in firing order.
struct LidarScan {
  std::vector<Vec3f> points;           ///< sensor frame
  std::vector<std::uint32_t> rays;     ///< rays[i]: the ray of points[i] (azimuth * beams + beam)
  std::vector<std::uint8_t> returned;  ///< 1: a return; 0: a no-return marker
  std::size_t returns{0};              ///< points with returned = 1
};

class LidarSimulator {
 public:
  /// Builds the Embree scene of `world` (world frame). @throws InputError for a model out of
  /// range (beams or azimuth steps 0, fields of view outside [-90, 90] deg or fov_up <
  /// fov_down, a negative or non-finite range or noise, or max_range 0 with an empty world)
  /// @throws std::runtime_error when Embree fails (no supported CPU, out of memory)
  LidarSimulator(const TriangleMesh& world, const LidarModel& model,
                 const LidarCasting& casting = {});
  ~LidarSimulator();
  LidarSimulator(LidarSimulator&&) noexcept;
  LidarSimulator& operator=(LidarSimulator&&) noexcept;
  LidarSimulator(const LidarSimulator&) = delete;
  LidarSimulator& operator=(const LidarSimulator&) = delete;

  /// The model, with max_range resolved.
  [[nodiscard]] const LidarModel& model() const { return model_; }
  [[nodiscard]] const LidarCasting& casting() const { return casting_; }
  /// beams x azimuth_steps.
  [[nodiscard]] std::uint32_t rayCount() const {
    return static_cast<std::uint32_t>(directions_.size());
  }
  /// Elevation of beam b, radians.
  [[nodiscard]] double elevation(std::uint32_t beam) const;
  /// Azimuth of step a, radians in [0, 2 pi).
  [[nodiscard]] double azimuth(std::uint32_t step) const;
  /// Unit direction of ray r in the sensor frame.
  [[nodiscard]] const Vec3& direction(std::uint32_t ray) const { return directions_[ray]; }

  /// One revolution from `sensor_in_world` (X_world_sensor). Draws the range noise from `rng`.
  /// Safe to call from several threads at once (each with its own generator). The quaternion
  /// is normalized. @throws InputError for a non-finite position or a zero or non-finite
  /// quaternion
  [[nodiscard]] LidarScan scan(const Pose& sensor_in_world, Rng& rng) const;
  /// Rays cast by every scan so far.
  [[nodiscard]] std::uint64_t raysCast() const;
  /// Triangles in the scene.
  [[nodiscard]] std::size_t triangles() const;

 private:
  struct Scene;
  LidarModel model_;
  LidarCasting casting_;
  std::vector<Vec3> directions_;
  std::vector<std::uint32_t> order_;  // the rays in cast order
  std::unique_ptr<Scene> scene_;
};

}  // namespace voxprm
