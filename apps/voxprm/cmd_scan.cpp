// voxprm scan: simulates a spinning multi-beam LIDAR moving through a problem's world and writes
// one point cloud per scan and the sensor's trajectory (TUM), as a folder that the scan-set
// reader (sensor/scan_set.h) matches back by timestamp. The poses come from a TUM trajectory or
// from a path that voxprm plans for the cfg's problem, followed at constant speed
// (sensor/trajectory_follower.h) with the sensor mounted on the robot.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "command.h"
#include "output_paths.h"
#include "planner_options.h"
#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"
#include "voxprm/core/memory.h"
#include "voxprm/core/names.h"
#include "voxprm/core/progress.h"
#include "voxprm/core/rng.h"
#include "voxprm/core/timer.h"
#include "voxprm/geometry/robot_radii.h"
#include "voxprm/planning/planner.h"
#include "voxprm/problem/planning_setup.h"
#include "voxprm/problem/problem.h"
#include "voxprm/problem/queries_file.h"
#include "voxprm/sensor/lidar_sim.h"
#include "voxprm/sensor/point_cloud.h"
#include "voxprm/sensor/trajectory.h"
#include "voxprm/sensor/trajectory_follower.h"

namespace voxprm::cli {
namespace {

namespace fs = std::filesystem;

// The defaults that come from the world and the robot (said in --help and the report).
/// Arc length between consecutive scans along a planned path, in robot circumscribed radii.
constexpr double kScanSpacingRadii = 0.25;
/// Range noise sigma as a fraction of the sensor's range: a Velodyne HDL-32E's 2 cm at its 100 m.
constexpr double kNoisePerRange = 1.0 / 5000.0;
/// Scan rates up to this (Hz): file names carry microseconds, so scans 100 us apart keep apart.
constexpr double kMaxRateHz = 10000.0;
/// Trajectory timestamps: in [0, kMaxTimestamp) seconds (a file name's timestamp has no sign),
/// consecutive ones at least kMinTimeStep apart (names resolve 1 us; matching picks the nearest).
constexpr double kMaxTimestamp = 1e12;
constexpr double kMinTimeStep = 1e-5;
/// Default --max-output-mb: the scans a run may write, 8 GiB (as the default memory limit).
constexpr double kDefaultMaxOutputMb = 8192.0;
/// Memory per ray of a scan: the simulator's direction and cast order (24 + 4 B), the ranges
/// (4 B), the scan's point, ray id and flag (17 B), the intensities (4 B) and the encoded file
/// (16 B). Embree's per-thread stream of 1024 rays and the scene are not per ray.
constexpr std::uint64_t kScanBytesPerRay = 24 + 4 + 4 + 17 + 4 + 16;

struct ScanOptions {
  std::string cfg;
  std::string trajectory;       // TUM file of sensor poses; empty: plan the cfg's problem
  std::optional<double> speed;  // world units per second along the planned path
  // Integers as std::int64_t (planner_options.h); checkOptions puts them in range.
  std::int64_t beams{32};
  double fov_up_deg{15.0};
  double fov_down_deg{-25.0};
  std::int64_t horizontal{1024};
  double rate_hz{10.0};
  std::optional<double> range;
  std::optional<double> noise;
  std::string seed{"1"};
  std::optional<double> time_limit_s;
  std::vector<double> mount;  // X Y Z [QX QY QZ QW], the sensor in the robot frame
  std::int64_t threads{2};
  std::string format{"ply"};
  bool no_return_markers{false};
  std::optional<double> max_output_mb;
  std::string out_dir;
  bool json{false};
};

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// @throws InputError "<name>: must be a finite number > 0, got <v>"
void requirePositive(const std::string& name, double v) {
  if (!(v > 0.0 && std::isfinite(v)))
    throw InputError(name + ": must be a finite number > 0, got " + number(v));
}

/// The sensor's pose in the robot frame from --mount's 3 or 7 numbers.
Pose mountPose(const std::vector<double>& v) {
  if (v.empty()) return {};
  if (v.size() != 3 && v.size() != 7)
    throw InputError("--mount: expected 3 numbers (X Y Z) or 7 (X Y Z QX QY QZ QW), got " +
                     std::to_string(v.size()));
  std::vector<double> all = v;
  if (all.size() == 3) all.insert(all.end(), {0.0, 0.0, 0.0, 1.0});
  return poseFromNumbers(std::span<const double, 7>(all.data(), 7), "--mount");
}

bool isScanFile(const fs::path& file) {
  std::string ext = file.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".ply" || ext == ".pcd" || ext == ".bin";
}

/// A scan folder is read whole (sensor/scan_set.h), so it must hold one run's scans only.
/// @throws InputError "--out-dir: folder '<dir>' already holds <n> scan file(s) (first:
///         '<name>'); give a new or empty folder: a scan folder is read whole"
void requireNoScansIn(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  std::vector<std::string> scans;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    std::error_code fec;
    if (name.empty() || name.front() == '.' || !e.is_regular_file(fec)) continue;
    if (isScanFile(e.path())) scans.push_back(name);
  }
  if (scans.empty()) return;
  std::sort(scans.begin(), scans.end());
  throw InputError("--out-dir: folder '" + dir.string() + "' already holds " +
                   std::to_string(scans.size()) +
                   (scans.size() == 1 ? " scan file" : " scan files") + " (first: '" +
                   scans.front() + "'); give a new or empty folder: a scan folder is read whole");
}

void checkOptions(const ScanOptions& o) {
  requireInRange("--beams", o.beams, {1, 4096});
  requireInRange("--horizontal", o.horizontal, {1, 1 << 20});
  if (o.beams * o.horizontal > (1 << 26))
    throw InputError("--beams x --horizontal: must be at most 67108864 rays a scan, got " +
                     std::to_string(o.beams) + " x " + std::to_string(o.horizontal) + " = " +
                     std::to_string(o.beams * o.horizontal));
  requireInInterval("--fov-up", o.fov_up_deg, -90.0, 90.0);
  requireInInterval("--fov-down", o.fov_down_deg, -90.0, 90.0);
  if (o.fov_up_deg < o.fov_down_deg)
    throw InputError("--fov-up: must be at least --fov-down (" + number(o.fov_down_deg) +
                     "), got " + number(o.fov_up_deg));
  requireInHalfOpenInterval("--rate", o.rate_hz, 0.0, kMaxRateHz);
  if (o.range) requirePositive("--range", *o.range);
  if (o.noise) requireNonNegative("--noise", *o.noise);
  if (o.speed) requirePositive("--speed", *o.speed);
  if (o.time_limit_s) requireTimeLimit("--time-limit", *o.time_limit_s);
  (void)parseSeed("--seed", o.seed);
  requireThreadCount("--threads", o.threads);
  (void)mountPose(o.mount);
  requireKnown("--format", o.format, {"ply", "bin"});
  // A limit past 2^64 bytes (inf too) is no limit, as voxelize's --max-memory-mb.
  if (o.max_output_mb && !(*o.max_output_mb > 0.0))
    throw InputError("--max-output-mb: must be a positive number, got " + number(*o.max_output_mb));
  requireOutputFolder("--out-dir", o.out_dir);
  requireNoScansIn(o.out_dir);
}

/// @throws InputError when a trajectory's timestamps cannot name scan files: negative or past
///         kMaxTimestamp, or two closer than kMinTimeStep.
void checkTimestamps(const std::vector<StampedPose>& poses, const std::string& file) {
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double t = poses[i].time;
    if (!(t >= 0.0 && t < kMaxTimestamp))
      throw InputError("--trajectory: '" + file + "' pose " + std::to_string(i + 1) +
                       " has timestamp " + number(t) +
                       "; scan file names need timestamps in [0, 1e12) s");
    if (i > 0 && t - poses[i - 1].time < kMinTimeStep) {
      std::ostringstream m;
      m << "--trajectory: '" << file << "' poses " << i << " and " << i + 1 << " are "
        << t - poses[i - 1].time
        << " s apart; scan file names need timestamps at least 1e-05 s apart";
      throw InputError(m.str());
    }
  }
}

/// Arc length of the positions.
double pathLength(const std::vector<Pose>& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i].p - path[i - 1].p).norm();
  return length;
}

/// "scan_<index, zero-padded to `width`>_<t, 6 decimals>.<ext>": name order is time order and
/// the timestamp is the one matchScans reads.
std::string scanFileName(std::size_t index, int width, double t, const std::string& ext) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "scan_%0*zu_%.6f.%s", width, index, t, ext.c_str());
  return buf;
}

/// What the run did.
struct ScanReport {
  std::string problem{}, cfg{};
  std::string source{};         // "plan" or "trajectory"
  std::string trajectory_in{};  // the --trajectory file
  std::uint64_t seed{0};
  unsigned threads{0};
  LidarModel model{};
  bool range_default{false}, noise_default{false}, speed_default{false};
  double robot_radius{0.0};  // circumscribed
  Pose mount{};
  std::string format{};
  // Planning (source "plan").
  std::string planner{}, sampler{};
  double time_limit_s{0.0};
  bool solved{true};
  std::string status{};
  double plan_s{0.0};
  // The motion.
  double path_length{0.0};
  std::optional<double> speed{};  // along the path; a trajectory's mean speed
  double duration_s{0.0};         // first to last scan
  // The scans.
  std::size_t scans{0};
  std::uint32_t rays_per_scan{0};
  std::size_t points_min{0}, points_median{0}, points_max{0};
  std::uint64_t points{0}, returns{0}, rays_cast{0};
  double scan_s{0.0};   // inside LidarSimulator::scan
  double write_s{0.0};  // writing the files (each fsync'ed and renamed)
  std::uint64_t estimate_bytes{0}, bytes_written{0};
  double time_s{0.0};  // everything after the problem is loaded
  std::string out_dir{}, trajectory_out{};
  std::vector<std::string> files{};  // the scans, in time order
  [[nodiscard]] double raysPerSecond() const {
    return scan_s > 0.0 ? static_cast<double>(rays_cast) / scan_s : 0.0;
  }
};

/// The scans' size on disk at most (every ray returning), each file rounded up to 4 KiB blocks,
/// checked against --max-output-mb, the memory of a scan and of the poses, and the free space.
/// @throws InputError naming the estimate and the limit.
std::uint64_t checkOutputSize(const ScanOptions& o, std::size_t scans, std::uint64_t rays) {
  const std::uint64_t per_point = o.format == "bin" || o.no_return_markers ? 16 : 12;
  const std::uint64_t header = o.format == "bin" ? 0 : 160;  // PLY's, rounded up
  // The nearest existing folder of the output: its file system's free space.
  fs::path at = fs::absolute(o.out_dir);
  std::error_code ec;
  while (!fs::exists(at, ec) && at != at.parent_path()) at = at.parent_path();
  const fs::space_info space = fs::space(at, ec);
  const std::uint64_t block = 4096;
  const std::uint64_t file = (header + rays * per_point + block - 1) / block * block;
  const double total_d = static_cast<double>(file) * static_cast<double>(scans);
  const std::uint64_t total =
      total_d < 0x1p64 ? file * static_cast<std::uint64_t>(scans) : UINT64_MAX;
  std::ostringstream detail;
  detail << scans << (scans == 1 ? " scan" : " scans") << " of up to " << rays << " points at "
         << per_point << " B per point";
  const double limit_mb = o.max_output_mb.value_or(kDefaultMaxOutputMb);
  const double limit = limit_mb * 1024.0 * 1024.0;
  if (limit < 0x1p64 && total_d > limit)
    throw InputError("scan output needs up to " + formatBytes(total) + " (" + detail.str() +
                     "), more than the output limit of " +
                     formatBytes(static_cast<std::uint64_t>(limit)) + " (--max-output-mb)");
  requireMemory(
      rays * kScanBytesPerRay, kDefaultMemoryLimitBytes, "lidar scan",
      std::to_string(rays) + " rays at " + std::to_string(kScanBytesPerRay) + " B per ray");
  requireMemory(scans * (sizeof(TimedPose) + sizeof(StampedPose)), kDefaultMemoryLimitBytes,
                "scan poses", std::to_string(scans) + " poses");
  if (!ec && space.available != static_cast<std::uintmax_t>(-1) && total > space.available)
    throw InputError("scan output needs up to " + formatBytes(total) + " (" + detail.str() +
                     "), more than the " + formatBytes(space.available) +
                     " free on the file system of '" + at.string() + "'");
  return total;
}

/// Plans the cfg's problem as `voxprm plan` does (its default planner, the voxel sampler) and
/// returns the path, or an empty one when none was found within the time limit.
std::vector<Pose> planPath(const Problem& pb, const ScanOptions& o, ScanReport& r) {
  const Stopwatch watch;
  r.planner = kDefaultPlanner;
  r.sampler = "voxel";
  r.time_limit_s = o.time_limit_s.value_or(defaultTimeLimitSeconds(pb));
  PlanningSetup setup(pb, {.sampler = r.sampler, .threads = r.threads});
  PlannerConfig config;
  config.threads = r.threads;
  config.seed = r.seed;
  Progress progress("roadmap samples", 0, !quiet() && !o.json);
  config.progress = &progress;
  auto planner = makePlanner(r.planner, setup.planningContext(), config);
  const PlanResult result = planner->solve(Deadline(r.time_limit_s - watch.seconds()));
  progress.finish();
  r.plan_s = watch.seconds();
  r.solved = result.solved();
  r.status = std::string(toString(result.status));
  return r.solved ? result.path : std::vector<Pose>{};
}

/// Runs the scans and writes them; r.solved false (nothing written) when planning found no path.
ScanReport computeScan(const ScanOptions& o) {
  checkOptions(o);  // before any file is read
  std::vector<StampedPose> given;
  if (!o.trajectory.empty()) {
    given = readTrajectory(o.trajectory);
    checkTimestamps(given, o.trajectory);
  }
  const Problem pb = loadProblem(o.cfg);
  const Stopwatch wall;  // everything after the problem is loaded

  ScanReport r{.problem = pb.name,
               .cfg = o.cfg,
               .source = o.trajectory.empty() ? "plan" : "trajectory",
               .trajectory_in = o.trajectory,
               .seed = parseSeed("--seed", o.seed),
               .threads = static_cast<unsigned>(o.threads),
               .format = o.format};
  LidarModel& m = r.model;
  m.beams = static_cast<std::uint32_t>(o.beams);
  m.fov_up_deg = o.fov_up_deg;
  m.fov_down_deg = o.fov_down_deg;
  m.azimuth_steps = static_cast<std::uint32_t>(o.horizontal);
  m.no_return_markers = o.no_return_markers;
  r.range_default = !o.range;
  m.max_range = o.range.value_or(pb.world.bounds().extent().norm());
  if (!(m.max_range > 0.0))
    throw InputError("--range: must be given (> 0) for a world of zero extent");
  r.noise_default = !o.noise;
  m.range_noise_sigma = o.noise.value_or(m.max_range * kNoisePerRange);
  r.rays_per_scan = static_cast<std::uint32_t>(o.beams * o.horizontal);
  r.mount = mountPose(o.mount);
  r.robot_radius = robotRadii(pb.robot).circumscribed;

  // The sensor's poses and their times.
  std::vector<StampedPose> poses;
  if (!o.trajectory.empty()) {
    std::vector<Pose> path;
    for (const StampedPose& s : given) path.push_back(s.pose);
    r.path_length = pathLength(path);
    r.duration_s = given.back().time - given.front().time;
    if (r.duration_s > 0.0) r.speed = r.path_length / r.duration_s;
    r.estimate_bytes = checkOutputSize(o, given.size(), r.rays_per_scan);
    poses = std::move(given);
  } else {
    r.speed_default = !o.speed;
    const double speed = o.speed.value_or(kScanSpacingRadii * r.robot_radius * o.rate_hz);
    requirePositive("--speed", speed);  // a robot of no extent has no default
    r.speed = speed;
    const std::vector<Pose> path = planPath(pb, o, r);
    if (!r.solved) {
      r.time_s = wall.seconds();
      return r;
    }
    r.path_length = pathLength(path);
    // As scanPosesAlongPath counts them: up to the first scan at or past the path's end.
    const double step = speed / o.rate_hz;
    const double last = std::ceil(r.path_length / step);
    const std::size_t scans =
        last < 1e9 ? static_cast<std::size_t>(last) + 1 : std::size_t{1000000001};
    r.estimate_bytes = checkOutputSize(o, scans, r.rays_per_scan);
    for (const auto& [t, robot] : scanPosesAlongPath(path, speed, o.rate_hz)) {
      // X_world_sensor = X_world_robot * X_robot_sensor.
      const Pose sensor{robot.apply(r.mount.p), (robot.q * r.mount.q).normalized()};
      poses.push_back({t, sensor});
    }
  }
  r.scans = poses.size();
  r.duration_s = poses.back().time - poses.front().time;

  const LidarSimulator sim(pb.world, m, {.threads = r.threads});
  const OutputFolder folder("--out-dir", o.out_dir);
  const fs::path dir = folder.path();
  const int width = std::max<int>(6, static_cast<int>(std::to_string(r.scans - 1).size()));
  const Rng base(r.seed);
  std::vector<std::size_t> counts;
  counts.reserve(r.scans);
  Progress progress("scans", r.scans, !quiet() && !o.json);
  for (std::size_t k = 0; k < r.scans; ++k) {
    // Scan k's noise: its own stream of the seed, whatever else the run drew.
    Rng rng = base.fork(k);
    const Stopwatch cast;
    LidarScan scan = sim.scan(poses[k].pose, rng);
    r.scan_s += cast.seconds();
    PointCloud cloud;
    if (m.no_return_markers) {
      cloud.intensity.reserve(scan.points.size());
      for (const std::uint8_t ret : scan.returned) cloud.intensity.push_back(ret ? 1.0f : 0.0f);
    }
    cloud.points = std::move(scan.points);
    counts.push_back(cloud.points.size());
    r.points += cloud.points.size();
    r.returns += scan.returns;
    const fs::path file = dir / scanFileName(k, width, poses[k].time, o.format);
    const Stopwatch writing;
    writeOutput("--out-dir", [&] { writePointCloud(file, cloud); });
    r.write_s += writing.seconds();
    r.bytes_written += fs::file_size(file);
    r.files.push_back(file.string());
    progress.add();
  }
  progress.finish();
  r.trajectory_out = (dir / "trajectory.txt").string();
  writeOutput("--out-dir", [&] { writeTrajectory(r.trajectory_out, poses); });
  r.bytes_written += fs::file_size(r.trajectory_out);
  r.rays_cast = sim.raysCast();
  r.out_dir = dir.string();
  std::vector<std::size_t> sorted = counts;
  std::sort(sorted.begin(), sorted.end());
  r.points_min = sorted.front();
  r.points_max = sorted.back();
  r.points_median = sorted[(sorted.size() - 1) / 2];
  r.time_s = wall.seconds();
  return r;
}

nlohmann::json poseJson(const Pose& x) {
  return {x.p.x(), x.p.y(), x.p.z(), x.q.x(), x.q.y(), x.q.z(), x.q.w()};
}

void printJson(const ScanReport& r) {
  nlohmann::json j;
  j["problem"] = r.problem;
  j["cfg"] = r.cfg;
  j["source"] = r.source;
  j["trajectory_in"] =
      r.trajectory_in.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.trajectory_in);
  j["seed"] = r.seed;
  j["threads"] = r.threads;
  j["beams"] = r.model.beams;
  j["fov_up_deg"] = r.model.fov_up_deg;
  j["fov_down_deg"] = r.model.fov_down_deg;
  j["horizontal"] = r.model.azimuth_steps;
  j["rays_per_scan"] = r.rays_per_scan;
  j["range"] = r.model.max_range;
  j["range_default"] = r.range_default;
  j["noise"] = r.model.range_noise_sigma;
  j["noise_default"] = r.noise_default;
  j["no_return_markers"] = r.model.no_return_markers;
  j["format"] = r.format;
  j["robot_radius"] = r.robot_radius;
  if (r.source == "plan") {
    j["mount"] = poseJson(r.mount);
    j["planner"] = r.planner;
    j["sampler"] = r.sampler;
    j["time_limit_s"] = r.time_limit_s;
    j["plan_s"] = r.plan_s;
    j["status"] = r.status;
  }
  j["solved"] = r.solved;
  j["speed"] = r.speed ? nlohmann::json(*r.speed) : nlohmann::json(nullptr);
  j["speed_default"] = r.speed_default;
  j["path_length"] = r.path_length;
  j["time_s"] = r.time_s;
  if (!r.solved) {
    std::cout << j.dump() << "\n";
    return;
  }
  j["duration_s"] = r.duration_s;
  j["scans"] = r.scans;
  j["points_per_scan"] = {
      {"min", r.points_min}, {"median", r.points_median}, {"max", r.points_max}};
  j["points"] = r.points;
  j["returns"] = r.returns;
  j["rays_cast"] = r.rays_cast;
  j["scan_s"] = r.scan_s;
  j["rays_per_s"] = r.raysPerSecond();
  j["write_s"] = r.write_s;
  j["estimate_bytes"] = r.estimate_bytes;
  j["bytes_written"] = r.bytes_written;
  j["out_dir"] = r.out_dir;
  j["trajectory"] = r.trajectory_out;
  j["files"] = r.files;
  std::cout << j.dump() << "\n";
}

void printText(const ScanReport& r) {
  const LidarModel& m = r.model;
  std::cout << r.problem << ": " << r.scans << (r.scans == 1 ? " scan" : " scans");
  if (r.source == "plan")
    std::cout << " along the path planned by " << r.planner << " with the " << r.sampler
              << " sampler (seed " << r.seed << ", " << r.threads << " thread(s), " << std::fixed
              << std::setprecision(3) << r.plan_s << " s)\n"
              << std::defaultfloat;
  else
    std::cout << " at the poses of " << r.trajectory_in << "\n";
  std::cout << std::setprecision(6) << "sensor:  " << m.beams << " beams from " << m.fov_down_deg
            << " to " << m.fov_up_deg << " deg x " << m.azimuth_steps << " azimuth steps ("
            << r.rays_per_scan << " rays a scan); range " << m.max_range
            << (r.range_default ? " (default: the world box's diagonal)" : "") << ", noise sigma "
            << m.range_noise_sigma << (r.noise_default ? " (default: range / 5000)" : "") << "\n";
  std::cout << "motion:  path length " << r.path_length;
  if (r.speed) std::cout << ", speed " << *r.speed << " units/s";
  if (r.speed_default)
    std::cout << " (default: a quarter of the robot's circumscribed radius " << r.robot_radius
              << " between scans)";
  if (r.source == "trajectory" && r.speed) std::cout << " (mean)";
  std::cout << ", " << r.duration_s << " s of scans";
  if (r.source == "plan")
    std::cout << "; sensor mount " << r.mount.p.x() << " " << r.mount.p.y() << " " << r.mount.p.z()
              << " (quaternion " << r.mount.q.x() << " " << r.mount.q.y() << " " << r.mount.q.z()
              << " " << r.mount.q.w() << ") in the robot frame";
  std::cout << "\n";
  std::cout << "points:  per scan min " << r.points_min << ", median " << r.points_median
            << ", max " << r.points_max << "; " << r.returns << " returns of " << r.rays_cast
            << " rays cast" << (m.no_return_markers ? " (no-return markers: intensity 0)" : "")
            << "\n";
  std::cout << std::setprecision(3) << "time:    ray casting " << std::fixed << r.scan_s
            << " s = " << std::defaultfloat << r.raysPerSecond() * 1e-6 << " M rays/s; writing "
            << std::fixed << r.write_s << " s; total " << std::fixed << r.time_s << " s\n"
            << std::defaultfloat;
  std::cout << "wrote:   " << r.out_dir << ": " << r.scans
            << (r.format == "bin" ? " KITTI .bin" : " binary PLY")
            << (r.scans == 1 ? " scan (" : " scans (")
            << fs::path(r.files.front()).filename().string();
  if (r.scans > 1) std::cout << " .. " << fs::path(r.files.back()).filename().string();
  std::cout << ") and trajectory.txt (TUM, T_world_sensor), " << formatBytes(r.bytes_written)
            << "\n";
}

int runScan(const ScanOptions& o) {
  const ScanReport r = computeScan(o);
  if (!r.solved) {
    std::cerr << "voxprm: no path found for " << r.problem << " within the time limit of "
              << r.time_limit_s << " s (seed " << r.seed << "); nothing written\n";
    if (o.json) printJson(r);
    return kExitNoSolution;
  }
  printReport(r, o.json);
  return kExitSolved;
}

const Registrar reg(
    "scan", "Simulate a spinning LIDAR along a path or trajectory and write its scans", 35,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<ScanOptions>();
      sub.add_option("cfg", o->cfg, "OMPL.app problem (.cfg): the world, and the robot")
          ->required();
      auto* traj =
          sub.add_option("--trajectory", o->trajectory,
                         "scan at these poses: a TUM trajectory (timestamp tx ty tz qx qy qz qw, "
                         "the sensor's T_world_sensor; timestamps in [0, 1e12) s, at least "
                         "1e-5 s apart); without it, voxprm plans the cfg's problem (prm, "
                         "voxel sampler) and the robot follows the path");
      auto* speed = sub.add_option(
          "--speed", o->speed,
          "world units per second along the planned path (> 0; default: the robot's "
          "circumscribed radius x rate / 4, so that scans are a quarter radius apart)");
      sub.add_option("--beams", o->beams, "lasers stacked in elevation (1..4096)")
          ->capture_default_str();
      sub.add_option("--fov-up", o->fov_up_deg, "elevation of the top beam, deg ([-90, 90])")
          ->capture_default_str();
      sub.add_option("--fov-down", o->fov_down_deg,
                     "elevation of the bottom beam, deg ([-90, 90], at most --fov-up)")
          ->capture_default_str();
      sub.add_option("--horizontal", o->horizontal,
                     "azimuth steps of a revolution (1..1048576; beams x steps at most 2^26)")
          ->capture_default_str();
      sub.add_option("--rate", o->rate_hz, "scans per second, Hz ((0, 10000])")
          ->capture_default_str();
      sub.add_option("--range", o->range,
                     "longest range that returns, world units (> 0; default: the diagonal of "
                     "the world mesh's bounding box)");
      sub.add_option("--noise", o->noise,
                     "standard deviation of the Gaussian range noise, world units (>= 0; "
                     "default: range / 5000, a Velodyne HDL-32E's 2 cm at its 100 m)");
      addSeedOption(sub, o->seed, "random seed of the planner and of the range noise");
      auto* time_limit = sub.add_option(
          "--time-limit", o->time_limit_s,
          timeLimitHelp("seconds for planning (default: the cfg's [benchmark] time_limit, else "
                        "60)"));
      auto* mount = sub.add_option("--mount", o->mount,
                                   "the sensor's pose in the robot frame: X Y Z [QX QY QZ QW] "
                                   "(default: at the robot's reference point, its orientation)")
                        ->expected(3, 7);
      traj->excludes(speed)->excludes(time_limit)->excludes(mount);
      sub.add_option("--threads", o->threads, threadsHelp("planning and ray-casting threads"))
          ->capture_default_str();
      sub.add_option("--format", o->format,
                     "scan files: ply (binary little-endian PLY, float x y z) or bin (KITTI: "
                     "float32 x y z intensity)")
          ->capture_default_str();
      sub.add_flag("--no-return-markers", o->no_return_markers,
                   "also write a point at the range along each ray that does not return, "
                   "intensity 0 (returns get intensity 1)");
      sub.add_option("--max-output-mb", o->max_output_mb,
                     "refuse runs whose scans could need more disk (MiB; default 8192; inf: no "
                     "limit); runs that could exceed the free space are refused too");
      sub.add_option("--out-dir", o->out_dir,
                     "folder of the scans (scan_<index>_<t>.<ext>, sensor frame) and "
                     "trajectory.txt (TUM, T_world_sensor); it may not hold scan files yet")
          ->required();
      sub.add_flag("--json", o->json, "print one JSON object");
      sub.footer(
          "Frames: the sensor's x forward, y left, z up. Scan pose = X_world_robot * "
          "X_robot_sensor (--mount); with --trajectory the file's poses are the sensor's and "
          "--mount, --speed and --time-limit are refused. Scan k's noise is drawn from its own "
          "stream of the seed: the same seed gives the same bytes with any --threads.\n"
          "Exit status: 0 written, 1 no path within the time limit (nothing written), 2 bad "
          "input.");
      return [o] { return runScan(*o); };
    });

}  // namespace
}  // namespace voxprm::cli
