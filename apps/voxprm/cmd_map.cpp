// voxprm map: integrates a stream of range scans (a folder of point clouds matched to a TUM
// trajectory) into the rolling map (voxel/rolling_map.h): clamped log-odds occupancy with
// free-space clearing, a window that follows the sensor, and its exact distance field and medial
// voxels updated after every scan. Writes the map at the end (and every K scans): PNG slices,
// occupied and medial voxels as PLY, .npy arrays, the trajectory used and per-scan timings.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "command.h"
#include "output_paths.h"
#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/core/memory.h"
#include "voxprm/core/progress.h"
#include "voxprm/core/timer.h"
#include "voxprm/sensor/octomap_prior.h"
#include "voxprm/sensor/point_cloud.h"
#include "voxprm/sensor/scan_set.h"
#include "voxprm/sensor/trajectory.h"
#include "voxprm/viz/npy.h"
#include "voxprm/viz/slice_png.h"
#include "voxprm/voxel/rolling_map.h"

namespace voxprm::cli {
namespace {

/// Voxels per window axis: 8..1024 (the incremental field allows 4096; a window of 1024^3
/// voxels already needs 20 GiB).
constexpr IntRange kWindowRange{8, 1024};
/// The map's file names, in the output folder and in each snapshot folder.
constexpr const char* kMapJson = "map.json";

struct MapOptions {
  std::string scans;
  std::string trajectory;
  std::string match{"auto"};
  double max_time_difference{0.02};
  std::vector<std::int64_t> window{128};
  std::optional<double> voxel_size;
  std::string prior;
  std::int64_t every{0};
  std::int64_t recentre{0};
  std::string out_dir{"voxprm-out/map"};
  bool npy{false};
  bool json{false};
  double min_range{0.0};
  std::optional<double> max_range;
  std::string unknown{"free"};
  std::int64_t truncation{0};
  std::int64_t relaxation{2};
  bool medial_distance{false};
  double prob_hit{0.7};
  double prob_miss{0.4};
  std::optional<double> max_memory_mb;
};

std::string number(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

Vec3i windowDims(const MapOptions& o) {
  if (o.window.size() == 1) return Vec3i::Constant(static_cast<int>(o.window[0]));
  return {static_cast<int>(o.window[0]), static_cast<int>(o.window[1]),
          static_cast<int>(o.window[2])};
}

std::uint64_t memoryLimit(const MapOptions& o) {
  if (!o.max_memory_mb) return kDefaultMemoryLimitBytes;
  const double bytes = *o.max_memory_mb * 1024.0 * 1024.0;
  return bytes < 0x1p64 ? static_cast<std::uint64_t>(bytes) : UINT64_MAX;
}

void checkOptions(const MapOptions& o) {
  if (o.match != "auto" && o.match != "index" && o.match != "timestamp")
    throw InputError("--match: unknown rule '" + o.match + "' (expected auto, index or timestamp)");
  requireInHalfOpenInterval("--max-time-difference", o.max_time_difference, 0.0, 1e9);
  if (o.window.size() != 1 && o.window.size() != 3)
    throw InputError("--window: expected N or NX NY NZ, got " + std::to_string(o.window.size()) +
                     " numbers");
  for (const std::int64_t n : o.window) requireInRange("--window", n, kWindowRange);
  if (o.voxel_size && !(*o.voxel_size > 0.0 && std::isfinite(*o.voxel_size)))
    throw InputError("--voxel-size: must be a positive number (world units), got " +
                     number(*o.voxel_size));
  requireAtLeast("--every", o.every, 0);
  {
    const Vec3i d = windowDims(o);
    requireInRange("--recentre", o.recentre, IntRange{0, d.minCoeff() / 2 - 1});
  }
  requireNonNegative("--min-range", o.min_range);
  if (o.max_range && !(*o.max_range > o.min_range))
    throw InputError("--max-range: must be a number above --min-range (" + number(o.min_range) +
                     "), got " + number(*o.max_range));
  if (o.unknown != "free" && o.unknown != "occupied")
    throw InputError("--unknown: expected free or occupied, got '" + o.unknown + "'");
  requireInRange("--truncation", o.truncation, {0, 4096});
  requireInRange("--relaxation", o.relaxation, kRelaxationRange);
  if (!(o.prob_hit > 0.5 && o.prob_hit < 1.0))
    throw InputError("--prob-hit: must be in (0.5, 1), got " + number(o.prob_hit));
  if (!(o.prob_miss > 0.0 && o.prob_miss < 0.5))
    throw InputError("--prob-miss: must be in (0, 0.5), got " + number(o.prob_miss));
  if (o.max_memory_mb && !(*o.max_memory_mb > 0.0))
    throw InputError("--max-memory-mb: must be a positive number, got " + number(*o.max_memory_mb));
  if (!o.prior.empty()) (void)octoMapFormatOf(o.prior);
  requireOutputFolder("--out-dir", o.out_dir);
}

/// One integrated scan: what it held, what it changed and the time of each stage.
struct ScanRecord {
  std::size_t index{0};  // in matching order
  std::string file;
  std::size_t pose_index{0};
  double time{0.0};  // the pose's timestamp
  std::uint64_t skipped_no_return{0};
  ScanStats stats;
  Vec3i moved{Vec3i::Zero()};  // window move before the scan, in voxels
  std::uint64_t prior_voxels{0};
  std::uint64_t changed_voxels{0};  // distances that changed (and voxels that entered)
  double read_s{0}, move_s{0}, integrate_s{0}, distance_s{0};
  [[nodiscard]] double totalSeconds() const { return read_s + move_s + integrate_s + distance_s; }
};

nlohmann::json toJson(const ScanRecord& r) {
  const ScanStats& s = r.stats;
  return {{"index", r.index},
          {"file", r.file},
          {"pose_index", r.pose_index},
          {"time", r.time},
          {"points", s.points},
          {"skipped_no_return", r.skipped_no_return},
          {"dropped_near", s.dropped_near},
          {"dropped_invalid", s.dropped_invalid},
          {"max_range_rays", s.max_range_rays},
          {"hit_voxels", s.hit_voxels},
          {"free_voxels", s.free_voxels},
          {"cells_walked", s.cells_walked},
          {"site_changes", s.site_changes},
          {"moved", {r.moved.x(), r.moved.y(), r.moved.z()}},
          {"prior_voxels", r.prior_voxels},
          {"changed_voxels", r.changed_voxels},
          {"stages",
           {{"read_s", r.read_s},
            {"move_s", r.move_s},
            {"integrate_s", r.integrate_s},
            {"distance_s", r.distance_s}}},
          {"total_s", r.totalSeconds()}};
}

/// The counts of the window's voxels.
struct WindowCounts {
  std::uint64_t occupied{0}, free{0}, unknown{0}, medial{0};
  double max_clearance{0.0};  // the largest finite distance of a free voxel
};

WindowCounts countWindow(const RollingMap& map) {
  WindowCounts c;
  const GridGeometry& g = map.grid();
  for (std::size_t id = 0; id < g.voxelCount(); ++id) {
    const Vec3i lattice = map.windowLow() + g.voxel(id);
    if (map.unknown(lattice))
      ++c.unknown;
    else if (map.occupiedCell(lattice))
      ++c.occupied;
    else
      ++c.free;
    if (map.medial(id)) ++c.medial;
    if (!map.occupied(id)) {
      const double d = map.voxelDistance(id);
      if (std::isfinite(d)) c.max_clearance = std::max(c.max_clearance, d);
    }
  }
  return c;
}

/// The settings the map was built with, as map.json records them.
struct MapSettings {
  std::string scans_dir, trajectory, prior;
  ScanMatchRule matched_by{ScanMatchRule::by_index};
  bool voxel_size_derived{false};
};

const char* ruleName(ScanMatchRule r) {
  return r == ScanMatchRule::by_timestamp ? "timestamp" : "index";
}

nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json vec(const Vec3i& v) { return {v.x(), v.y(), v.z()}; }

/// Writes the map's files into `dir`: map.json, slices through the sensor's voxel, occupied and
/// medial voxels as PLY, the trajectory so far and (with --npy) the arrays. @return the files.
std::vector<std::filesystem::path> writeMapFiles(const std::filesystem::path& dir,
                                                 const RollingMap& map, const MapOptions& o,
                                                 const MapSettings& settings,
                                                 const std::vector<StampedPose>& poses,
                                                 std::size_t scans_integrated) {
  (void)createFolder(dir);
  std::vector<std::filesystem::path> files;
  const GridGeometry& g = map.grid();
  const std::size_t n = g.voxelCount();
  const WindowCounts counts = countWindow(map);

  // Slices through the voxel of the last pose (the window's centre voxel).
  const Vec3i at = poses.empty() ? Vec3i(g.dims() / 2)
                                 : Vec3i(map.latticeVoxel(poses.back().pose.p) - map.windowLow());
  const auto unknown = [&map, &g](std::size_t id) {
    return map.unknown(map.windowLow() + g.voxel(id));
  };
  for (int a = 0; a < 3; ++a) {
    files.push_back(dir / (std::string("slice_") + "xyz"[a] + ".png"));
    const int index = std::clamp(at[a], 0, g.dims()[a] - 1);
    writeFileAtomic(files.back(), encodePng(renderSlice(map, static_cast<SliceAxis>(a), index,
                                                        counts.max_clearance, unknown)));
  }

  PointCloud occupied, medial;
  for (std::size_t id = 0; id < n; ++id) {
    const Vec3i lattice = map.windowLow() + g.voxel(id);
    if (map.occupiedCell(lattice)) {
      occupied.points.push_back(map.centre(lattice).cast<float>());
      occupied.intensity.push_back(map.logOddsAt(lattice));
    }
    if (map.medial(id)) {
      medial.points.push_back(map.centre(lattice).cast<float>());
      medial.intensity.push_back(static_cast<float>(map.voxelDistance(id)));
    }
  }
  files.push_back(dir / "occupied.ply");
  writePointCloud(files.back(), occupied);
  files.push_back(dir / "medial.ply");
  writePointCloud(files.back(), medial);
  files.push_back(dir / "trajectory.txt");
  writeTrajectory(files.back(), poses);

  if (o.npy) {
    const std::vector<std::size_t> shape = npyShape(g);
    std::vector<std::uint8_t> state(n), med(n);
    std::vector<float> odds(n), dist(n);
    for (std::size_t id = 0; id < n; ++id) {
      const Vec3i lattice = map.windowLow() + g.voxel(id);
      state[id] = map.unknown(lattice) ? 2 : map.occupiedCell(lattice) ? 1 : 0;
      odds[id] = map.logOddsAt(lattice);
      dist[id] = static_cast<float>(map.voxelDistance(id));
      med[id] = map.medial(id) ? 1 : 0;
    }
    files.push_back(dir / "occupancy.npy");
    writeFileAtomic(files.back(), npyBytes(std::span<const std::uint8_t>(state), shape));
    files.push_back(dir / "log_odds.npy");
    writeFileAtomic(files.back(), npyBytes(std::span<const float>(odds), shape));
    files.push_back(dir / "distance.npy");
    writeFileAtomic(files.back(), npyBytes(std::span<const float>(dist), shape));
    files.push_back(dir / "medial.npy");
    writeFileAtomic(files.back(), npyBytes(std::span<const std::uint8_t>(med), shape));
    if (map.hasMedialDistance()) {
      for (std::size_t id = 0; id < n; ++id)
        dist[id] = static_cast<float>(map.voxelMedialDistance(id));
      files.push_back(dir / "medial_distance.npy");
      writeFileAtomic(files.back(), npyBytes(std::span<const float>(dist), shape));
    }
  }

  const RollingMapConfig& c = map.config();
  nlohmann::json j;
  j["format"] = "voxprm-map";
  j["version"] = 1;
  j["scans_dir"] = settings.scans_dir;
  j["trajectory"] = settings.trajectory;
  j["matched_by"] = ruleName(settings.matched_by);
  j["prior"] = settings.prior.empty() ? nlohmann::json(nullptr) : nlohmann::json(settings.prior);
  j["scans_integrated"] = scans_integrated;
  j["voxel_size"] = c.voxel_size;
  j["voxel_size_derived"] = settings.voxel_size_derived;
  j["lattice_origin"] = vec(c.lattice_origin);
  j["window"] = {{"dims", vec(c.dims)},
                 {"low_voxel", vec(map.windowLow())},
                 {"min", vec(g.bounds().min)},
                 {"max", vec(g.bounds().max)}};
  j["settings"] = {{"min_range", c.min_range},
                   {"max_range", std::isfinite(c.max_range) ? nlohmann::json(c.max_range)
                                                            : nlohmann::json(nullptr)},
                   {"unknown", c.unknown_is_occupied ? "occupied" : "free"},
                   {"truncation", c.truncation},
                   {"relaxation", c.relaxation},
                   {"medial_distance", c.medial_distance},
                   {"hit", c.hit},
                   {"miss", c.miss},
                   {"clamp_min", c.clamp_min},
                   {"clamp_max", c.clamp_max}};
  j["voxels"] = {{"occupied", counts.occupied},
                 {"free", counts.free},
                 {"unknown", counts.unknown},
                 {"medial", counts.medial},
                 {"max_clearance", counts.max_clearance}};
  j["arrays"] =
      "npy shape (nz, ny, nx): arr[k, j, i] is window voxel (i, j, k), centred at min + (i, j, k "
      "+ 0.5) voxel_size; occupancy 0 free, 1 occupied, 2 unknown; log_odds NaN unknown; "
      "distance in world units, inf where the window has no obstacle";
  files.push_back(dir / kMapJson);
  writeFileAtomic(files.back(), j.dump(1) + "\n");
  return files;
}

/// The prior map resampled onto the window's lattice over the prior's whole extent.
struct Prior {
  LatticeBox box;
  std::vector<float> log_odds;  // NaN unknown
  std::uint64_t leaves{0};

  [[nodiscard]] float at(const Vec3i& c) const {
    const Vec3i v = c - box.lo;
    if ((v.array() < 0).any() || (v.array() >= box.dims.array()).any())
      return std::numeric_limits<float>::quiet_NaN();
    return log_odds[static_cast<std::size_t>(v.x()) +
                    static_cast<std::size_t>(box.dims.x()) *
                        (static_cast<std::size_t>(v.y()) +
                         static_cast<std::size_t>(box.dims.y()) * static_cast<std::size_t>(v.z()))];
  }
};

Prior loadPrior(const std::filesystem::path& file, const RollingMapConfig& c,
                std::uint64_t memory_limit) {
  const OctoMapPrior octo = readOctoMap(file, memory_limit);
  Prior p;
  p.leaves = octo.leaves.size();
  p.box.origin = c.lattice_origin;
  p.box.voxel_size = c.voxel_size;
  if (octo.leaves.empty()) return p;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const OctoLeaf& l : octo.leaves) {
    lo = lo.cwiseMin(l.centre - Vec3::Constant(l.size / 2));
    hi = hi.cwiseMax(l.centre + Vec3::Constant(l.size / 2));
  }
  const Vec3 a = ((lo - c.lattice_origin) / c.voxel_size).array().floor();
  const Vec3 b = ((hi - c.lattice_origin) / c.voxel_size).array().ceil();
  const Vec3 extent = b - a;
  const double voxels = extent.prod();
  if (!(extent.maxCoeff() < 1e6) || !(voxels < 1e12))
    throw InputError("--prior: '" + file.string() + "' spans " + number(extent.x()) + " x " +
                     number(extent.y()) + " x " + number(extent.z()) + " voxels of " +
                     number(c.voxel_size) + ", too many to resample");
  p.box.lo = a.cast<int>();
  p.box.dims = extent.cast<int>();
  p.log_odds = resampleLogOdds(octo, p.box, c.occupied_above, memory_limit);
  return p;
}

/// Sets the prior's value in the window's voxels that are in `lo_new + [0, n)` but not in
/// `lo_old + [0, n)` (all of them when `lo_old` is empty). @return voxels set
std::uint64_t fillFromPrior(RollingMap& map, const Prior& prior,
                            const std::optional<Vec3i>& lo_old) {
  if (prior.log_odds.empty()) return 0;
  const Vec3i n = map.dims(), lo = map.windowLow();
  std::uint64_t set = 0;
  Vec3i v;
  for (v.z() = 0; v.z() < n.z(); ++v.z())
    for (v.y() = 0; v.y() < n.y(); ++v.y())
      for (v.x() = 0; v.x() < n.x(); ++v.x()) {
        const Vec3i c = lo + v;
        if (lo_old) {
          const Vec3i u = c - *lo_old;
          if ((u.array() >= 0).all() && (u.array() < n.array()).all()) {
            // Inside the old window: skip the rest of this x row that stays inside.
            const int skip = std::min(n.x() - v.x(), n.x() - u.x()) - 1;
            v.x() += skip;
            continue;
          }
        }
        const float value = prior.at(c);
        if (std::isnan(value)) continue;
        map.setLogOdds(c, std::clamp(value, map.config().clamp_min, map.config().clamp_max));
        ++set;
      }
  return set;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(at));
  const std::size_t k = std::min(i + 1, v.size() - 1);
  return v[i] + (at - static_cast<double>(i)) * (v[k] - v[i]);
}

/// The voxel size when --voxel-size is not given: the window spans twice the 95th percentile
/// range of the first scan's points (its typical view) along its longest axis.
double derivedVoxelSize(const PointCloud& first, const Vec3i& dims, const std::string& file) {
  std::vector<double> ranges;
  ranges.reserve(first.points.size());
  for (const Vec3f& p : first.points)
    if (p.allFinite()) ranges.push_back(p.cast<double>().norm());
  const double r = percentile(ranges, 0.95);
  if (!(r > 0.0))
    throw InputError("--voxel-size: not given, and the first scan '" + file +
                     "' has no point away from the sensor to derive it from");
  return 2.0 * r / dims.maxCoeff();
}

struct MapReport {
  std::string scans_dir, trajectory, out_dir;
  ScanMatchRule matched_by{ScanMatchRule::by_index};
  std::size_t scans{0}, poses{0};
  std::uint64_t other_files{0};
  Vec3i dims{Vec3i::Zero()};
  double voxel_size{0.0};
  bool voxel_size_derived{false};
  std::uint64_t prior_leaves{0};
  std::size_t bytes_per_voxel{0};
  WindowCounts counts;
  std::vector<ScanRecord> records;
  std::size_t snapshots{0};
  double total_s{0.0};
  std::uint64_t peak_rss_bytes{0};
  std::vector<std::filesystem::path> files;
};

nlohmann::json stageSummary(const std::vector<ScanRecord>& records, double ScanRecord::*field) {
  std::vector<double> v;
  for (const ScanRecord& r : records) v.push_back(r.*field);
  return {{"median", percentile(v, 0.5)},
          {"p99", percentile(v, 0.99)},
          {"max", v.empty() ? 0.0 : *std::max_element(v.begin(), v.end())}};
}

MapReport computeMap(const MapOptions& o) {
  checkOptions(o);
  Stopwatch total;
  const std::uint64_t memory_limit = memoryLimit(o);
  const std::vector<StampedPose> trajectory = readTrajectory(o.trajectory);
  ScanMatchOptions match;
  match.rule = o.match == "index"       ? ScanMatchRule::by_index
               : o.match == "timestamp" ? ScanMatchRule::by_timestamp
                                        : ScanMatchRule::automatic;
  match.max_time_difference = o.max_time_difference;
  const ScanSet set = matchScans(o.scans, trajectory, o.trajectory, match);

  RollingMapConfig c;
  c.dims = windowDims(o);
  c.min_range = o.min_range;
  if (o.max_range) c.max_range = *o.max_range;
  c.unknown_is_occupied = o.unknown == "occupied";
  c.truncation = static_cast<std::uint32_t>(o.truncation);
  c.relaxation = static_cast<int>(o.relaxation);
  c.medial_distance = o.medial_distance;
  c.hit = logOdds(o.prob_hit);
  c.miss = logOdds(o.prob_miss);

  // The first scan is read before the map exists: it may set the voxel size.
  Stopwatch read_watch;
  PointCloud cloud = readPointCloud(set.scans.front().file, memory_limit);
  double first_read_s = read_watch.seconds();
  const bool derived = !o.voxel_size;
  c.voxel_size = o.voxel_size ? *o.voxel_size
                              : derivedVoxelSize(cloud, c.dims, set.scans.front().file.string());

  const std::uint64_t voxels = static_cast<std::uint64_t>(c.dims.x()) *
                               static_cast<std::uint64_t>(c.dims.y()) *
                               static_cast<std::uint64_t>(c.dims.z());
  const std::uint64_t per_voxel =
      4 + 1 + 1 + IncrementalEdt::kBytesPerVoxel * (c.medial_distance ? 2 : 1) + (o.npy ? 10 : 0);
  std::ostringstream detail;
  detail << c.dims.x() << " x " << c.dims.y() << " x " << c.dims.z() << " voxels of " << per_voxel
         << " bytes";
  requireMemory(voxels * per_voxel, memory_limit, "the map's window", detail.str());

  const std::filesystem::path out_dir(o.out_dir);
  const OutputFolder folder("--out-dir", out_dir);
  MapSettings settings{
      .scans_dir = std::filesystem::absolute(o.scans).lexically_normal().string(),
      .trajectory = std::filesystem::absolute(o.trajectory).lexically_normal().string(),
      .prior = o.prior.empty() ? std::string() : std::filesystem::absolute(o.prior).string(),
      .matched_by = set.matched_by,
      .voxel_size_derived = derived};
  // Files this run writes, removed again when a later scan turns out bad: a failed run leaves
  // nothing behind (the folder itself goes with OutputFolder).
  std::vector<std::filesystem::path> written;
  try {
    Prior prior;
    if (!o.prior.empty()) prior = loadPrior(o.prior, c, memory_limit);

    RollingMap map(c, trajectory[set.scans.front().pose_index].pose.p);
    (void)fillFromPrior(map, prior, std::nullopt);
    MapReport r;
    r.scans_dir = o.scans;
    r.trajectory = o.trajectory;
    r.out_dir = out_dir.string();
    r.matched_by = set.matched_by;
    r.scans = set.scans.size();
    r.poses = trajectory.size();
    r.other_files = set.other_files;
    r.dims = c.dims;
    r.voxel_size = c.voxel_size;
    r.voxel_size_derived = derived;
    r.prior_leaves = prior.leaves;
    r.bytes_per_voxel = map.bytesPerVoxel();

    Progress progress("map", set.scans.size(), !quiet() && !o.json);
    std::vector<StampedPose> used;
    std::vector<Vec3> points;
    for (std::size_t i = 0; i < set.scans.size(); ++i) {
      const MatchedScan& scan = set.scans[i];
      ScanRecord rec;
      rec.index = i;
      rec.file = scan.file.filename().string();
      rec.pose_index = scan.pose_index;
      const StampedPose& pose = trajectory[scan.pose_index];
      rec.time = pose.time;
      if (i > 0) {
        read_watch.reset();
        cloud = readPointCloud(scan.file, memory_limit);
        first_read_s = read_watch.seconds();
      }
      rec.read_s = first_read_s;
      rec.skipped_no_return = cloud.skipped_no_return;
      points.resize(cloud.points.size());
      for (std::size_t k = 0; k < points.size(); ++k) points[k] = cloud.points[k].cast<double>();

      Stopwatch stage;
      const Vec3i lo_old = map.windowLow();
      rec.moved = map.moveTo(pose.pose.p, static_cast<int>(o.recentre));
      if (rec.moved != Vec3i::Zero()) rec.prior_voxels = fillFromPrior(map, prior, lo_old);
      rec.move_s = stage.seconds();
      stage.reset();
      rec.stats = map.integrate(pose.pose, points);
      rec.integrate_s = stage.seconds();
      stage.reset();
      rec.changed_voxels = map.updateDistance().size();
      rec.distance_s = stage.seconds();
      used.push_back(pose);
      r.records.push_back(rec);
      progress.add(1);

      const bool last = i + 1 == set.scans.size();
      if (o.every > 0 && (i + 1) % static_cast<std::size_t>(o.every) == 0 && !last) {
        char name[32];
        std::snprintf(name, sizeof name, "%06zu", i + 1);
        writeOutput("--out-dir", [&] {
          for (auto& f : writeMapFiles(out_dir / "snapshots" / name, map, o, settings, used, i + 1))
            written.push_back(std::move(f));
        });
        ++r.snapshots;
      }
    }
    progress.finish();

    writeOutput("--out-dir", [&] {
      r.files = writeMapFiles(out_dir, map, o, settings, used, used.size());
      nlohmann::json timings;
      timings["scans"] = nlohmann::json::array();
      for (const ScanRecord& rec : r.records) timings["scans"].push_back(toJson(rec));
      r.files.push_back(out_dir / "timings.json");
      writeFileAtomic(r.files.back(), timings.dump(1) + "\n");
    });
    r.counts = countWindow(map);
    r.total_s = total.seconds();
    r.peak_rss_bytes = peakRssBytes();
    return r;
  } catch (...) {
    std::error_code ec;
    for (const auto& f : written) std::filesystem::remove(f, ec);
    if (!written.empty()) {
      // Snapshot folders this run made (each held only this run's files).
      std::filesystem::path snaps = out_dir / "snapshots";
      for (const auto& f : written) std::filesystem::remove(f.parent_path(), ec);
      std::filesystem::remove(snaps, ec);
    }
    throw;
  }
}

void printJson(const MapReport& r) {
  nlohmann::json j;
  j["scans_dir"] = r.scans_dir;
  j["trajectory"] = r.trajectory;
  j["matched_by"] = ruleName(r.matched_by);
  j["scans"] = r.scans;
  j["poses"] = r.poses;
  j["other_files"] = r.other_files;
  j["window"] = vec(r.dims);
  j["voxel_size"] = r.voxel_size;
  j["voxel_size_derived"] = r.voxel_size_derived;
  j["prior_leaves"] = r.prior_leaves;
  j["bytes_per_voxel"] = r.bytes_per_voxel;
  j["voxels"] = {{"occupied", r.counts.occupied},
                 {"free", r.counts.free},
                 {"unknown", r.counts.unknown},
                 {"medial", r.counts.medial},
                 {"max_clearance", r.counts.max_clearance}};
  std::uint64_t points = 0;
  for (const ScanRecord& rec : r.records) points += rec.stats.points;
  j["points"] = points;
  j["per_scan_seconds"] = {{"read", stageSummary(r.records, &ScanRecord::read_s)},
                           {"move", stageSummary(r.records, &ScanRecord::move_s)},
                           {"integrate", stageSummary(r.records, &ScanRecord::integrate_s)},
                           {"distance", stageSummary(r.records, &ScanRecord::distance_s)}};
  j["snapshots"] = r.snapshots;
  j["total_seconds"] = r.total_s;
  j["peak_rss_bytes"] = r.peak_rss_bytes;
  nlohmann::json files = nlohmann::json::array();
  for (const auto& f : r.files) files.push_back(f.string());
  j["files"] = files;
  std::cout << j.dump() << "\n";
}

void printText(const MapReport& r) {
  std::uint64_t points = 0;
  for (const ScanRecord& rec : r.records) points += rec.stats.points;
  std::cout << "scans:     " << r.scans << " from " << r.scans_dir << " matched by "
            << ruleName(r.matched_by) << " to " << r.trajectory << " (" << r.poses << " poses)";
  if (r.other_files > 0) std::cout << "; " << r.other_files << " other files skipped";
  std::cout << "\n"
            << "points:    " << points << "\n"
            << "window:    " << r.dims.x() << " x " << r.dims.y() << " x " << r.dims.z()
            << " voxels of " << r.voxel_size
            << (r.voxel_size_derived ? " (derived: twice the first scan's 95th percentile range)"
                                     : "")
            << ", " << r.bytes_per_voxel << " bytes per voxel\n";
  if (r.prior_leaves > 0) std::cout << "prior:     " << r.prior_leaves << " octree leaves\n";
  std::cout << "voxels:    occupied " << r.counts.occupied << ", free " << r.counts.free
            << ", unknown " << r.counts.unknown << ", medial " << r.counts.medial
            << "; max clearance " << r.counts.max_clearance << "\n";
  std::vector<double> read, move, integrate, distance;
  for (const ScanRecord& rec : r.records) {
    read.push_back(rec.read_s);
    move.push_back(rec.move_s);
    integrate.push_back(rec.integrate_s);
    distance.push_back(rec.distance_s);
  }
  std::cout << std::fixed << std::setprecision(2) << "per scan:  median / p99 ms: read "
            << 1e3 * percentile(read, 0.5) << " / " << 1e3 * percentile(read, 0.99) << ", move "
            << 1e3 * percentile(move, 0.5) << " / " << 1e3 * percentile(move, 0.99)
            << ", integrate " << 1e3 * percentile(integrate, 0.5) << " / "
            << 1e3 * percentile(integrate, 0.99) << ", distance " << 1e3 * percentile(distance, 0.5)
            << " / " << 1e3 * percentile(distance, 0.99) << "\n"
            << std::setprecision(3) << "total:     " << r.total_s << " s, peak RSS "
            << std::defaultfloat << formatBytes(r.peak_rss_bytes) << "\n";
  if (r.snapshots > 0)
    std::cout << "snapshots: " << r.snapshots << " in " << r.out_dir << "/snapshots\n";
  for (std::size_t i = 0; i < r.files.size(); ++i)
    std::cout << (i == 0 ? "wrote:     " : "           ") << r.files[i].string() << "\n";
}

int runMap(const MapOptions& o) {
  printReport(computeMap(o), o.json);
  return kExitSolved;
}

const Registrar reg(
    "map",
    "Integrate range scans into a rolling occupancy window with its exact distance field and "
    "medial voxels",
    15, [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<MapOptions>();
      sub.add_option("--scans", o->scans,
                     "folder of scans: .ply, .pcd or .bin (KITTI) files, points in the sensor "
                     "frame")
          ->required();
      sub.add_option("--trajectory", o->trajectory,
                     "TUM trajectory: 'time x y z qx qy qz qw' per line, the sensor's pose in "
                     "the world")
          ->required();
      sub.add_option("--match", o->match,
                     "scan i to pose i in file-name order (index), each scan to the pose nearest "
                     "the timestamp in its name (timestamp), or timestamp when every name has "
                     "one (auto)")
          ->capture_default_str();
      sub.add_option("--max-time-difference", o->max_time_difference,
                     "seconds between a scan's name and its pose, matching by timestamp")
          ->capture_default_str();
      sub.add_option("--window", o->window, "window voxels: N (a cube) or NX NY NZ, each 8..1024")
          ->expected(1, 3)
          ->capture_default_str();
      sub.add_option("--voxel-size", o->voxel_size,
                     "voxel edge in world units (default: the window's longest axis spans twice "
                     "the first scan's 95th percentile range)");
      sub.add_option("--prior", o->prior,
                     "OctoMap .bt or .ot prior map: resampled to the voxel size, it fills the "
                     "window where it has data, and each slab that enters");
      sub.add_option("--every", o->every,
                     "also write the map after every K scans into <out-dir>/snapshots/<count> "
                     "(0: only at the end)")
          ->capture_default_str();
      sub.add_option("--recentre", o->recentre,
                     "move the window onto the sensor only when the sensor's voxel is more than "
                     "K voxels from the window's centre on some axis (0: at every scan whose "
                     "voxel is not the centre); fewer, larger moves make the scans between them "
                     "cheaper")
          ->capture_default_str();
      sub.add_option("--out-dir", o->out_dir, "where to write the map")->capture_default_str();
      sub.add_flag("--npy", o->npy,
                   "also write occupancy (0 free, 1 occupied, 2 unknown), log_odds, distance and "
                   "medial .npy arrays, shape (nz, ny, nx)");
      sub.add_option("--min-range", o->min_range,
                     "drop points nearer the sensor (the robot itself), world units")
          ->capture_default_str();
      sub.add_option("--max-range", o->max_range,
                     "rays longer than this clear free space up to it and do not hit (default: "
                     "no limit)");
      sub.add_option("--unknown", o->unknown,
                     "unknown voxels (never observed, and the window's outside) count as free or "
                     "occupied in the distance field")
          ->capture_default_str();
      sub.add_option("--truncation", o->truncation,
                     "distance field truncated at T voxels, exact below (0: exact everywhere; "
                     "0..4096)")
          ->capture_default_str();
      sub.add_option("--relaxation", o->relaxation,
                     "medial voxel: at most K of its 26 neighbours at least as far (0..26)")
          ->capture_default_str();
      sub.add_flag("--medial-distance", o->medial_distance,
                   "also keep the distance from the medial voxels");
      sub.add_option("--prob-hit", o->prob_hit,
                     "occupancy probability a hit adds, in (0.5, 1) (OctoMap's default)")
          ->capture_default_str();
      sub.add_option("--prob-miss", o->prob_miss,
                     "occupancy probability a ray passing through adds, in (0, 0.5) (OctoMap's "
                     "default)")
          ->capture_default_str();
      sub.add_option("--max-memory-mb", o->max_memory_mb,
                     "refuse a window or prior that needs more (MiB; default 8192)");
      sub.add_flag("--json", o->json, "print one JSON object and nothing else on stdout");
      sub.footer(
          "Writes map.json, slice_{x,y,z}.png (through the last pose), occupied.ply (voxel "
          "centres, intensity = log-odds), medial.ply (intensity = clearance), trajectory.txt "
          "(the poses used) and timings.json (one record per scan with its stages).\nExit "
          "status: 0 done, 2 bad input (nothing written).");
      return [o] { return runMap(*o); };
    });

}  // namespace
}  // namespace voxprm::cli
