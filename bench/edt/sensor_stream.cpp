// Maps from sensors, the stream benchmark (issue 22): a simulated LIDAR follows a bundled
// OMPL.app path through its world and every scan goes through a RollingMap (moveTo, integrate,
// updateDistance), timed per stage. In the same run, on the same stream:
//   - full: after each scan the window's sites (the same voxels, in logical order) go through
//     the product's full transform, distanceTransform then markMedial (and the medial distance
//     when --medial-distance), as VoxelMap computes them, 1 thread; the incremental field and
//     medial flags must equal it voxel for voxel (the differing voxels are counted);
//   - edt only: a bare IncrementalEdt shifted and fed the same site changes (the distance
//     update without the medial pass, what DynamicEDT3D does);
//   - DynamicEDT3D (Lau, Sprunk and Burgard; Debian's libdynamicedt3d-dev), when built with it:
//     "fixed", one grid covering every window of the stream (the union of their boxes, so it
//     never moves) fed the same site changes, including the clearing of the sites that leave
//     the window; and "reinit", a window-sized grid re-initialised (initializeMap) at each
//     window move and fed the changes otherwise. Both update only squared distances
//     (update(false)), as ours; their squared distances are compared with ours.
// The scans are cast (Embree, 1 thread) before anything is timed; every ray is fed (a ray that
// does not return clears to the range without a hit). Stages are timed by the thread's CPU time
// (--clock wall for wall time), since the machine is shared. Deterministic: the range noise
// comes from --seed, and everything else is a function of the options. Defaults are derived from
// each world (printed with the results): the voxel size makes the window span a third of the
// world's largest extent, the sensor range is half the window's side, the speed gives --scans scans
// along the path at --rate Hz. Run with --help for the options.
#include <malloc.h>
#include <time.h>

#if VOXPRM_HAVE_DYNAMICEDT3D
#include <dynamicEDT3D/dynamicEDT3D.h>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "voxprm/core/rng.h"
#include "voxprm/problem/problem.h"
#include "voxprm/sensor/lidar_sim.h"
#include "voxprm/sensor/trajectory_follower.h"
#include "voxprm/voxel/distance.h"
#include "voxprm/voxel/grid.h"
#include "voxprm/voxel/incremental_edt.h"
#include "voxprm/voxel/medial.h"
#include "voxprm/voxel/rolling_map.h"

namespace {

using namespace voxprm;

constexpr const char* kUsage =
    R"(voxprm_bench_sensor_stream: the rolling map on a simulated LIDAR stream
(docs/benchmarks.md, "Maps from sensors: stream benchmark").

Usage: voxprm_bench_sensor_stream [options]
  --worlds A,B        OMPL.app problems in data/omplapp whose bundled path the sensor follows
                      (default Apartment,cubicles)
  --scans N           scans along the path (sets the speed; default 300, >= 2)
  --rate HZ           scan rate (default 10)
  --window N          window voxels per axis, N^3 (default 128)
  --voxel-size H      voxel edge in world units (default: the world box's largest extent / 3N)
  --range R           sensor range (default: half the window's side, N H / 2)
  --beams B           LIDAR beams (default 64), from --fov-down to --fov-up degrees
  --azimuths A        azimuth steps per revolution (default 1600)
  --fov-up D, --fov-down D   (default 15 and -25)
  --noise S           range noise sigma, in voxels (default 0.25)
  --drop-no-returns   feed only the returns (default: every ray; one that does not return
                      clears to the range without a hit, as a LIDAR's max-range reading)
  --truncation T      distance truncation in voxels, ours and DynamicEDT3D's (default 0: none)
  --medial-distance   keep the distance from the medial voxels too (both sides)
  --relaxation K      medial relaxation (default 2)
  --recentre K        move the window (moveTo the sensor) only when the sensor's voxel is more
                      than K voxels from the window's centre on some axis (default 0: every
                      scan whose sensor voxel is not the centre)
  --full-every K      full recompute and check on every K-th scan (default 1; 0: never)
  --check-every K     compare the bare IncrementalEdt and DynamicEDT3D with the map on every
                      K-th scan (default 1)
  --no-bare-edt       leave the bare IncrementalEdt out (only with --no-dynamicedt3d, which
                      takes its site changes from it)
  --no-dynamicedt3d   leave DynamicEDT3D out
  --no-reinit         leave out DynamicEDT3D re-initialised at each move
  --only-first K      run only the first K scans of the stream (probes; the speed is kept)
  --seed S            range-noise seed (default 1)
  --clock cpu|wall    what the stages are timed by: this thread's CPU time (default) or wall
  --csv FILE          one row per scan and world
  --help
Times are seconds of one thread (CPU time unless --clock wall); medians, p99 (nearest rank) and means over the scans.
)";

bool g_wall_clock = false;  // --clock wall

/// Wall seconds.
double wallNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The stages' clock: this thread's CPU time (default; other jobs on the machine do not inflate
/// it), or wall time.
double now() {
  if (g_wall_clock) return wallNow();
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string loadAverage() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

/// Heap in use (glibc: mallinfo2 uordblks + hblkhd), bytes.
double heapInUse() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<double>(m.uordblks + m.hblkhd);
}

/// Resident set size, bytes.
double rss() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return 1024.0 * std::atof(line.c_str() + 6);
  return 0.0;
}

struct Summary {
  double median{0}, p99{0}, mean{0}, max{0};
  std::size_t n{0};
};

Summary summarize(std::vector<double> v) {
  Summary s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.median = v.size() % 2 == 1 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  const std::size_t rank =
      static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(v.size())));
  s.p99 = v[std::max<std::size_t>(rank, 1) - 1];
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  s.max = v.back();
  return s;
}

struct Options {
  std::vector<std::string> worlds{"Apartment", "cubicles"};
  int scans{300};
  double rate{10.0};
  int window{128};
  double voxel_size{0.0};
  double range{0.0};
  std::uint32_t beams{64}, azimuths{1600};
  double fov_up{15.0}, fov_down{-25.0};
  double noise_voxels{0.25};
  bool no_returns{true};
  std::uint32_t truncation{0};
  bool medial_distance{false};
  int relaxation{2};
  int full_every{1};
  bool dynamicedt3d{true};
  bool reinit{true};
  std::uint64_t seed{1};
  int only_first{0};
  int recentre{0};
  int check_every{1};
  bool bare{true};
  std::string csv;
};

[[noreturn]] void usageError(const std::string& what) {
  std::fprintf(stderr, "voxprm_bench_sensor_stream: %s (see --help)\n", what.c_str());
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) usageError(std::string(a) + " needs a value");
      return argv[++i];
    };
    const auto number = [&](double lo, double hi) {
      const std::string s = value();
      char* end = nullptr;
      const double x = std::strtod(s.c_str(), &end);
      if (end == s.c_str() || *end != '\0' || !(x >= lo && x <= hi))
        usageError(std::string(a) + ": expected a number in [" + std::to_string(lo) + ", " +
                   std::to_string(hi) + "], got '" + s + "'");
      return x;
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (a == "--worlds") {
      o.worlds.clear();
      std::stringstream ss(value());
      for (std::string w; std::getline(ss, w, ',');)
        if (!w.empty()) o.worlds.push_back(w);
      if (o.worlds.empty()) usageError("--worlds: no world");
    } else if (a == "--scans") {
      o.scans = static_cast<int>(number(2, 1e6));
    } else if (a == "--rate") {
      o.rate = number(1e-3, 1e4);
    } else if (a == "--window") {
      o.window = static_cast<int>(number(8, 1024));
    } else if (a == "--voxel-size") {
      o.voxel_size = number(0, 1e30);
    } else if (a == "--range") {
      o.range = number(0, 1e30);
    } else if (a == "--beams") {
      o.beams = static_cast<std::uint32_t>(number(1, 4096));
    } else if (a == "--azimuths") {
      o.azimuths = static_cast<std::uint32_t>(number(1, 1 << 16));
    } else if (a == "--fov-up") {
      o.fov_up = number(-90, 90);
    } else if (a == "--fov-down") {
      o.fov_down = number(-90, 90);
    } else if (a == "--noise") {
      o.noise_voxels = number(0, 1e3);
    } else if (a == "--drop-no-returns") {
      o.no_returns = false;
    } else if (a == "--truncation") {
      o.truncation = static_cast<std::uint32_t>(number(0, 4096));
    } else if (a == "--medial-distance") {
      o.medial_distance = true;
    } else if (a == "--relaxation") {
      o.relaxation = static_cast<int>(number(0, 26));
    } else if (a == "--full-every") {
      o.full_every = static_cast<int>(number(0, 1e6));
    } else if (a == "--no-dynamicedt3d") {
      o.dynamicedt3d = false;
    } else if (a == "--no-reinit") {
      o.reinit = false;
    } else if (a == "--no-bare-edt") {
      o.bare = false;
    } else if (a == "--check-every") {
      o.check_every = static_cast<int>(number(1, 1e6));
    } else if (a == "--recentre") {
      o.recentre = static_cast<int>(number(0, 1e6));
    } else if (a == "--only-first") {
      o.only_first = static_cast<int>(number(1, 1e6));
    } else if (a == "--seed") {
      o.seed = static_cast<std::uint64_t>(number(0, 1e18));
    } else if (a == "--clock") {
      const std::string c = value();
      if (c != "cpu" && c != "wall") usageError("--clock: cpu or wall, got '" + c + "'");
      g_wall_clock = c == "wall";
    } else if (a == "--csv") {
      o.csv = value();
    } else {
      usageError("unknown option '" + std::string(a) + "'");
    }
  }
  if (!o.bare && o.dynamicedt3d) o.dynamicedt3d = false;
  return o;
}

/// A site change, in lattice coordinates.
struct SiteChange {
  Vec3i c;
  bool site;
};

struct Box {
  Vec3i lo, hi;  // [lo, hi)
  [[nodiscard]] bool contains(const Vec3i& c) const {
    return (c.array() >= lo.array()).all() && (c.array() < hi.array()).all();
  }
};

#if VOXPRM_HAVE_DYNAMICEDT3D
/// A bool*** of n^3 as DynamicEDT3D's initializeMap takes it (it owns and frees it).
bool*** newGridMap(int n) {
  bool*** g = new bool**[static_cast<std::size_t>(n)];
  for (int x = 0; x < n; ++x) {
    g[x] = new bool*[static_cast<std::size_t>(n)];
    for (int y = 0; y < n; ++y) g[x][y] = new bool[static_cast<std::size_t>(n)]();
  }
  return g;
}
#endif

struct ScanRow {
  double move{0}, integrate{0}, update{0}, edt_only{0};
  double full{-1}, dyn_fixed{-1}, dyn_reinit{-1};
  bool moved{false};
  std::uint64_t points{0}, returns{0}, site_changes{0}, distance_changes{0}, cells_walked{0};
};

struct WorldResult {
  std::string name;
  std::vector<ScanRow> rows;
};

void printSummaryLine(const char* what, const Summary& s, double scale, const char* unit) {
  std::printf("  %-34s median %9.3f  p99 %9.3f  mean %9.3f  max %9.3f %s\n", what, s.median * scale,
              s.p99 * scale, s.mean * scale, s.max * scale, unit);
}

int runWorld(const Options& o, const std::string& name, std::FILE* csv) {
  const std::filesystem::path data = VOXPRM_DATA_DIR "/omplapp";
  const Problem pb = loadProblem(data / (name + ".cfg"));
  const std::vector<Pose> path = readPath(data / (name + ".path"));
  const Aabb wb = pb.world.bounds();
  const int n = o.window;
  const double h = o.voxel_size > 0 ? o.voxel_size : wb.extent().maxCoeff() / (3.0 * n);
  const double range = o.range > 0 ? o.range : 0.5 * n * h;
  double length = 0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i].p - path[i - 1].p).norm();
  const double speed = length * o.rate / (o.scans - 1);
  std::vector<TimedPose> poses = scanPosesAlongPath(path, speed, o.rate);
  if (o.only_first > 0 && poses.size() > static_cast<std::size_t>(o.only_first))
    poses.resize(static_cast<std::size_t>(o.only_first));

  // The scans, cast before anything is timed.
  LidarModel model;
  model.beams = o.beams;
  model.azimuth_steps = o.azimuths;
  model.fov_up_deg = o.fov_up;
  model.fov_down_deg = o.fov_down;
  model.max_range = range;
  model.range_noise_sigma = o.noise_voxels * h;
  model.no_return_markers = o.no_returns;
  const double t_cast0 = wallNow();
  const LidarSimulator sim(pb.world, model, LidarCasting{1, RayQuery::kStream});
  Rng rng(o.seed);
  std::vector<std::vector<Vec3f>> scans;
  std::vector<std::size_t> returns;
  scans.reserve(poses.size());
  for (const TimedPose& tp : poses) {
    LidarScan s = sim.scan(tp.second, rng);
    // A no-return marker lies at the range: put it a hair beyond the map's max_range, so that
    // the map clears along it without a hit (returns lie within the range).
    for (std::size_t i = 0; i < s.points.size(); ++i)
      if (s.returned[i] == 0) s.points[i] *= 1.001f;
    returns.push_back(s.returns);
    scans.push_back(std::move(s.points));
  }
  const double t_cast = wallNow() - t_cast0;
  std::size_t min_points = SIZE_MAX, min_returns = SIZE_MAX;
  std::vector<double> pts, rets;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    min_points = std::min(min_points, scans[i].size());
    min_returns = std::min(min_returns, returns[i]);
    pts.push_back(static_cast<double>(scans[i].size()));
    rets.push_back(static_cast<double>(returns[i]));
  }

  RollingMapConfig cfg;
  cfg.dims = Vec3i::Constant(n);
  cfg.voxel_size = h;
  cfg.lattice_origin = wb.min;
  cfg.max_range = range * 1.0005;
  cfg.truncation = o.truncation;
  cfg.relaxation = o.relaxation;
  cfg.medial_distance = o.medial_distance;

  std::printf("\n== %s: %zu triangles, world box %.1f x %.1f x %.1f, path %zu poses, %.1f long\n",
              name.c_str(), pb.world.size(), wb.extent().x(), wb.extent().y(), wb.extent().z(),
              path.size(), length);
  std::printf(
      "  stream: %zu scans at %.0f Hz, speed %.3f/s (%.3f = %.2f voxels a scan); window %d^3 of "
      "voxel %.4f (side %.1f)\n",
      poses.size(), o.rate, speed, speed / o.rate, speed / o.rate / h, n, h, n * h);
  std::printf(
      "  sensor: %u beams %.0f..%.0f deg x %u azimuths = %u rays, range %.2f (%.0f voxels), "
      "noise sigma %.3f (%.2f voxels), no-returns %s; seed %llu\n",
      o.beams, o.fov_down, o.fov_up, o.azimuths, sim.rayCount(), range, range / h,
      model.range_noise_sigma, o.noise_voxels, o.no_returns ? "fed as clearing rays" : "dropped",
      static_cast<unsigned long long>(o.seed));
  const Summary sp = summarize(pts), sr = summarize(rets);
  std::printf(
      "  points fed a scan: min %zu median %.0f; returns a scan: min %zu median %.0f; cast in "
      "%.2f s (not timed below)\n",
      min_points, sp.median, min_returns, sr.median, t_cast);
  std::printf(
      "  map: truncation %u, relaxation %d, medial distance %s, unknown = free, outside = free, "
      "OctoMap log-odds defaults; window recentred %s\n",
      o.truncation, o.relaxation, o.medial_distance ? "on" : "off",
      o.recentre == 0 ? "at every scan"
                      : ("when " + std::to_string(o.recentre) + " voxels off centre").c_str());

  // Memory: heap in use and RSS deltas around each structure's construction.
  double heap0 = heapInUse(), rss0 = rss();
  RollingMap rm(cfg, poses.front().second.p);
  const double rm_heap = heapInUse() - heap0, rm_rss = rss() - rss0;
  const double voxels = std::pow(static_cast<double>(n), 3);
  IncrementalEdt mirror(o.bare ? cfg.dims : Vec3i::Ones(), {.truncation = o.truncation});

  // The fixed grid of DynamicEDT3D: the union of the stream's windows.
  Box fixed{Vec3i::Constant(std::numeric_limits<int>::max()),
            Vec3i::Constant(std::numeric_limits<int>::min())};
  for (const TimedPose& tp : poses) {
    const Vec3i lo = rm.latticeVoxel(tp.second.p) - cfg.dims / 2;
    fixed.lo = fixed.lo.cwiseMin(lo);
    fixed.hi = fixed.hi.cwiseMax(lo + cfg.dims);
  }
  const Vec3i fd = fixed.hi - fixed.lo;
  const double fixed_voxels = static_cast<double>(fd.x()) * fd.y() * fd.z();
  bool use_dyn = false;
  double dyn_fixed_heap = 0, dyn_fixed_rss = 0, dyn_re_heap = 0, dyn_re_rss = 0;
#if VOXPRM_HAVE_DYNAMICEDT3D
  use_dyn = o.dynamicedt3d;
  const int dyn_max = o.truncation > 0 ? static_cast<int>(o.truncation * o.truncation) : 1 << 30;
  std::unique_ptr<DynamicEDT3D> dyn_fixed, dyn_re;
  std::vector<std::uint8_t> shadow;  // the fixed grid's sites as fed
  bool*** re_grid = nullptr;
  if (use_dyn) {
    heap0 = heapInUse();
    rss0 = rss();
    dyn_fixed = std::make_unique<DynamicEDT3D>(dyn_max);
    dyn_fixed->initializeEmpty(fd.x(), fd.y(), fd.z(), true);
    dyn_fixed->update(false);
    dyn_fixed_heap = heapInUse() - heap0;
    dyn_fixed_rss = rss() - rss0;
    shadow.assign(static_cast<std::size_t>(fixed_voxels), 0);
    if (o.reinit) {
      heap0 = heapInUse();
      rss0 = rss();
      dyn_re = std::make_unique<DynamicEDT3D>(dyn_max);
      re_grid = newGridMap(n);
      dyn_re->initializeMap(n, n, n, re_grid);
      dyn_re->update(false);
      dyn_re_heap = heapInUse() - heap0;
      dyn_re_rss = rss() - rss0;
    }
  }
  const auto shadowAt = [&](const Vec3i& c) -> std::uint8_t& {
    const Vec3i v = c - fixed.lo;
    return shadow[static_cast<std::size_t>(v.x()) +
                  static_cast<std::size_t>(fd.x()) *
                      (static_cast<std::size_t>(v.y()) + static_cast<std::size_t>(fd.y()) * v.z())];
  };
#endif
  std::printf("  DynamicEDT3D: %s; fixed grid %d x %d x %d (%.1f M voxels, %.1f x the window)\n",
              use_dyn ? (o.reinit ? "fixed grid and re-initialised window" : "fixed grid")
                      : "left out (not built with it, or --no-dynamicedt3d)",
              fd.x(), fd.y(), fd.z(), fixed_voxels * 1e-6, fixed_voxels / voxels);

  const std::size_t N = static_cast<std::size_t>(voxels);
  std::vector<std::uint8_t> flags(N);
  std::vector<float> full_d(N), full_md(o.medial_distance ? N : 0);
  const float clip_m =
      o.truncation > 0
          ? std::sqrt(static_cast<float>(o.truncation * o.truncation)) * static_cast<float>(h)
          : 0.0f;
  std::uint64_t diff_full_d = 0, diff_full_medial = 0, diff_full_md = 0, diff_mirror = 0;
  std::uint64_t diff_dyn_fixed = 0, diff_dyn_re = 0, checked_full = 0, checked_dyn = 0;
  std::uint64_t max_diff_dyn_fixed = 0, max_diff_dyn_re = 0;
  [[maybe_unused]] const std::uint32_t clip2 =
      o.truncation > 0 ? o.truncation * o.truncation : kNoSiteSquared;

  std::vector<ScanRow> rows;
  std::vector<SiteChange> changes;
  std::vector<Vec3> points;
  Box prev{rm.windowLow(), rm.windowLow() + cfg.dims};
  const double t_stream0 = wallNow();
  for (std::size_t s = 0; s < poses.size(); ++s) {
    const Pose& pose = poses[s].second;
    points.resize(scans[s].size());
    for (std::size_t i = 0; i < points.size(); ++i) points[i] = scans[s][i].cast<double>();
    ScanRow row;
    row.points = points.size();
    row.returns = returns[s];

    // Ours.
    double t0 = now();
    const Vec3i by = rm.moveTo(pose.p, o.recentre);
    double t1 = now();
    const ScanStats st = rm.integrate(pose, points);
    double t2 = now();
    const std::vector<std::uint32_t>& changed = rm.updateDistance();
    double t3 = now();
    row.move = t1 - t0;
    row.integrate = t2 - t1;
    row.update = t3 - t2;
    row.moved = by != Vec3i::Zero();
    row.site_changes = st.site_changes;
    row.distance_changes = changed.size();
    row.cells_walked = st.cells_walked;
    const Vec3i lo = rm.windowLow();
    const Box cur{lo, lo + cfg.dims};

    // The scan's site changes inside the window (every one changes that voxel's distance, so
    // it is in `changed`), found against the bare IncrementalEdt, which shifts with the window.
    const IncrementalEdt& field = rm.distanceField();
    changes.clear();
    if (o.bare) {
      t0 = now();
      if (row.moved) (void)mirror.shift(by, false);
      t1 = now();
      for (std::uint32_t p : changed) {
        const Vec3i v = field.logical(p);
        const bool site = field.siteAt(p);
        if (mirror.site(v) != site) changes.push_back({lo + v, site});
      }
      t2 = now();
      for (const SiteChange& c : changes) mirror.setSite(c.c - lo, c.site);
      (void)mirror.update();
      t3 = now();
      row.edt_only = (t1 - t0) + (t3 - t2);
    }

#if VOXPRM_HAVE_DYNAMICEDT3D
    if (use_dyn) {
      // The sites that left the window are cleared in the fixed grid: the window forgets them.
      std::vector<SiteChange> leaving;
      if (row.moved) {
        for (int a = 0; a < 3; ++a) {
          if (by[a] == 0) continue;
          Box slab = prev;
          if (by[a] > 0)
            slab.hi[a] = std::min(prev.hi[a], prev.lo[a] + by[a]);
          else
            slab.lo[a] = std::max(prev.lo[a], prev.hi[a] + by[a]);
          Vec3i c;
          for (c.z() = slab.lo.z(); c.z() < slab.hi.z(); ++c.z())
            for (c.y() = slab.lo.y(); c.y() < slab.hi.y(); ++c.y())
              for (c.x() = slab.lo.x(); c.x() < slab.hi.x(); ++c.x())
                if (!cur.contains(c) && shadowAt(c) != 0) {
                  shadowAt(c) = 0;
                  leaving.push_back({c, false});
                }
        }
      }
      for (const SiteChange& c : changes) shadowAt(c.c) = c.site ? 1 : 0;
      t0 = now();
      for (const auto* list : {&leaving, &changes})
        for (const SiteChange& c : *list) {
          const Vec3i v = c.c - fixed.lo;
          if (c.site)
            dyn_fixed->occupyCell(v.x(), v.y(), v.z());
          else
            dyn_fixed->clearCell(v.x(), v.y(), v.z());
        }
      dyn_fixed->update(false);
      row.dyn_fixed = now() - t0;
      if (dyn_re) {
        if (row.moved) {
          for (int x = 0; x < n; ++x)
            for (int y = 0; y < n; ++y)
              for (int z = 0; z < n; ++z) re_grid[x][y][z] = field.site({x, y, z});
          t0 = now();
          dyn_re->initializeMap(n, n, n, re_grid);
          dyn_re->update(false);
        } else {
          t0 = now();
          for (const SiteChange& c : changes) {
            const Vec3i v = c.c - lo;
            if (c.site)
              dyn_re->occupyCell(v.x(), v.y(), v.z());
            else
              dyn_re->clearCell(v.x(), v.y(), v.z());
          }
          dyn_re->update(false);
        }
        row.dyn_reinit = now() - t0;
      }
    }
#endif

    // Full recompute of the window's occupancy, and the checks (not timed).
    const bool do_full = o.full_every > 0 && s % static_cast<std::size_t>(o.full_every) == 0;
    if (do_full) {
      for (std::size_t id = 0; id < N; ++id) flags[id] = rm.occupied(id) ? kVoxelOccupied : 0;
      const DistanceOptions dopt{.metric = Metric::euclidean,
                                 .threads = 1,
                                 .squared = false,
                                 .scale = static_cast<float>(h)};
      t0 = now();
      distanceTransform(flags, kVoxelOccupied, cfg.dims, dopt, full_d);
      if (o.truncation > 0)
        for (float& d : full_d) d = std::min(d, clip_m);
      (void)markMedial(full_d, cfg.dims, o.relaxation, flags, 1);
      if (o.medial_distance) {
        distanceTransform(flags, kVoxelMedial, cfg.dims, dopt, full_md);
        if (o.truncation > 0)
          for (float& d : full_md) d = std::min(d, clip_m);
      }
      row.full = now() - t0;
      ++checked_full;
      for (std::size_t id = 0; id < N; ++id) {
        diff_full_d += rm.voxelDistance(id) != static_cast<double>(full_d[id]) ? 1 : 0;
        diff_full_medial += rm.medial(id) != ((flags[id] & kVoxelMedial) != 0) ? 1 : 0;
        if (o.medial_distance)
          diff_full_md += rm.voxelMedialDistance(id) != static_cast<double>(full_md[id]) ? 1 : 0;
      }
    }
    if (s % static_cast<std::size_t>(o.check_every) == 0) {
      // The bare IncrementalEdt against the map's field; DynamicEDT3D against both.
      Vec3i v;
      for (v.z() = 0; v.z() < n; ++v.z())
        for (v.y() = 0; v.y() < n; ++v.y())
          for (v.x() = 0; v.x() < n; ++v.x()) {
            const std::uint32_t e = field.squared(v);
            if (o.bare) diff_mirror += mirror.squared(v) != e ? 1 : 0;
#if VOXPRM_HAVE_DYNAMICEDT3D
            if (!use_dyn || e == kNoSiteSquared) continue;
            const Vec3i f = lo + v - fixed.lo;
            const std::uint32_t df =
                static_cast<std::uint32_t>(dyn_fixed->getSQCellDistance(f.x(), f.y(), f.z()));
            if (df != e && !(df >= clip2 && e >= clip2)) {
              ++diff_dyn_fixed;
              max_diff_dyn_fixed =
                  std::max<std::uint64_t>(max_diff_dyn_fixed, df > e ? df - e : e - df);
            }
            if (dyn_re) {
              const std::uint32_t dr =
                  static_cast<std::uint32_t>(dyn_re->getSQCellDistance(v.x(), v.y(), v.z()));
              if (dr != e && !(dr >= clip2 && e >= clip2)) {
                ++diff_dyn_re;
                max_diff_dyn_re =
                    std::max<std::uint64_t>(max_diff_dyn_re, dr > e ? dr - e : e - dr);
              }
            }
#endif
          }
      ++checked_dyn;
    }
    prev = cur;
    rows.push_back(row);
    if ((s + 1) % 50 == 0)
      std::fprintf(stderr, "%s: %zu scans, %.0f s\n", name.c_str(), s + 1, wallNow() - t_stream0);
    if (csv != nullptr)
      std::fprintf(csv, "%s,%zu,%d,%llu,%llu,%llu,%llu,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n",
                   name.c_str(), s, row.moved ? 1 : 0, static_cast<unsigned long long>(row.points),
                   static_cast<unsigned long long>(row.returns),
                   static_cast<unsigned long long>(row.site_changes),
                   static_cast<unsigned long long>(row.distance_changes), row.move, row.integrate,
                   row.update, row.edt_only, row.full, row.dyn_fixed, row.dyn_reinit);
  }
  const double t_stream = wallNow() - t_stream0;

  // Summaries.
  const auto col = [&](auto get, bool only_valid = false) {
    std::vector<double> v;
    for (const ScanRow& r : rows) {
      const double x = get(r);
      if (!only_valid || x >= 0) v.push_back(x);
    }
    return summarize(v);
  };
  const Summary s_move = col([](const ScanRow& r) { return r.move; });
  const Summary s_int = col([](const ScanRow& r) { return r.integrate; });
  const Summary s_upd = col([](const ScanRow& r) { return r.update; });
  const Summary s_all = col([](const ScanRow& r) { return r.move + r.integrate + r.update; });
  const Summary s_edt = col([](const ScanRow& r) { return r.edt_only; });
  const Summary s_full = col([](const ScanRow& r) { return r.full; }, true);
  const Summary s_df = col([](const ScanRow& r) { return r.dyn_fixed; }, true);
  const Summary s_dr = col([](const ScanRow& r) { return r.dyn_reinit; }, true);
  const Summary s_sc = col([](const ScanRow& r) { return static_cast<double>(r.site_changes); });
  const Summary s_dc =
      col([](const ScanRow& r) { return static_cast<double>(r.distance_changes); });
  const Summary s_cw = col([](const ScanRow& r) { return static_cast<double>(r.cells_walked); });
  std::size_t moves = 0;
  for (const ScanRow& r : rows) moves += r.moved ? 1 : 0;
  // Per-scan ratios of the same scan.
  std::vector<double> r_full, r_df, r_dr, r_df_edt;
  for (const ScanRow& r : rows) {
    if (r.full >= 0) r_full.push_back(r.full / r.update);
    if (r.dyn_fixed >= 0) r_df.push_back(r.dyn_fixed / r.update);
    if (r.dyn_fixed >= 0) r_df_edt.push_back(r.dyn_fixed / r.edt_only);
    if (r.dyn_reinit >= 0) r_dr.push_back(r.dyn_reinit / r.update);
  }

  std::printf(
      "  stream: %.1f s wall for %zu scans (all sides and checks); window moved on %zu scans\n",
      t_stream, rows.size(), moves);
  std::printf("  per scan (ms):\n");
  printSummaryLine("ours: window move (moveTo)", s_move, 1e3, "ms");
  printSummaryLine("ours: ray integration (integrate)", s_int, 1e3, "ms");
  printSummaryLine("ours: distance+medial (update)", s_upd, 1e3, "ms");
  printSummaryLine("ours: move+integrate+update", s_all, 1e3, "ms");
  if (o.bare) printSummaryLine("bare IncrementalEdt (shift+update)", s_edt, 1e3, "ms");
  if (s_full.n > 0) printSummaryLine("full recompute (EDT+medial)", s_full, 1e3, "ms");
  if (s_df.n > 0) printSummaryLine("DynamicEDT3D fixed grid", s_df, 1e3, "ms");
  if (s_dr.n > 0) printSummaryLine("DynamicEDT3D re-init at moves", s_dr, 1e3, "ms");
  std::printf("  per scan (counts):\n");
  printSummaryLine("site changes", s_sc, 1, "");
  printSummaryLine("voxels whose distance changed", s_dc, 1, "");
  printSummaryLine("cells walked by the rays", s_cw, 1, "");
  std::printf("  ratios (median over scans of the same scan's times):\n");
  if (!r_full.empty())
    std::printf("    full recompute / ours update: %.1fx (medians' ratio %.1fx)\n",
                summarize(r_full).median, s_full.median / s_upd.median);
  if (!r_df.empty())
    std::printf(
        "    DynamicEDT3D fixed / ours update: %.1fx (medians' ratio %.1fx); / bare "
        "IncrementalEdt: %.1fx\n",
        summarize(r_df).median, s_df.median / s_upd.median, summarize(r_df_edt).median);
  if (!r_dr.empty())
    std::printf("    DynamicEDT3D re-init / ours update: %.1fx (medians' ratio %.1fx)\n",
                summarize(r_dr).median, s_dr.median / s_upd.median);
  std::printf("  exactness (voxels differing, summed over the checked scans):\n");
  std::printf(
      "    full recompute vs ours over %llu scans: distance %llu, medial flag %llu%s\n",
      static_cast<unsigned long long>(checked_full), static_cast<unsigned long long>(diff_full_d),
      static_cast<unsigned long long>(diff_full_medial),
      o.medial_distance ? (", medial distance " + std::to_string(diff_full_md)).c_str() : "");
  if (o.bare)
    std::printf("    bare IncrementalEdt vs the map's field: %llu\n",
                static_cast<unsigned long long>(diff_mirror));
  if (use_dyn) {
    std::printf(
        "    DynamicEDT3D fixed grid vs ours over %llu scans: %llu voxels (%.4f%% of the "
        "voxels checked), largest |d^2 difference| %llu\n",
        static_cast<unsigned long long>(checked_dyn),
        static_cast<unsigned long long>(diff_dyn_fixed),
        100.0 * static_cast<double>(diff_dyn_fixed) / (voxels * static_cast<double>(checked_dyn)),
        static_cast<unsigned long long>(max_diff_dyn_fixed));
    if (o.reinit)
      std::printf(
          "    DynamicEDT3D re-initialised vs ours: %llu voxels (%.4f%%), largest %llu\n",
          static_cast<unsigned long long>(diff_dyn_re),
          100.0 * static_cast<double>(diff_dyn_re) / (voxels * static_cast<double>(checked_dyn)),
          static_cast<unsigned long long>(max_diff_dyn_re));
  }
  std::printf("  memory per voxel:\n");
  std::printf("    ours: bytesPerVoxel %zu; heap %.2f B, RSS %.2f B (construction / %d^3)\n",
              rm.bytesPerVoxel(), rm_heap / voxels, rm_rss / voxels, n);
  if (use_dyn) {
    std::printf("    DynamicEDT3D fixed grid: heap %.2f B, RSS %.2f B (/ %.1f M voxels)\n",
                dyn_fixed_heap / fixed_voxels, dyn_fixed_rss / fixed_voxels, fixed_voxels * 1e-6);
    if (o.reinit)
      std::printf("    DynamicEDT3D window: heap %.2f B, RSS %.2f B (/ %d^3)\n",
                  dyn_re_heap / voxels, dyn_re_rss / voxels, n);
  }
  std::printf(
      "    full recompute: 1 B flags + 4 B distance%s a voxel, plus the transform's scratch\n",
      o.medial_distance ? " + 4 B medial distance" : "");
  const bool exact =
      diff_full_d == 0 && diff_full_medial == 0 && diff_full_md == 0 && diff_mirror == 0;
  std::printf(
      "  targets: full/ours >= 10x: %s; DynamicEDT3D/ours >= 5x: %s; exact: %s; "
      "move+integrate+update median %.1f ms, p99 %.1f ms (< 100 ms: %s)\n",
      r_full.empty() ? "not run" : (summarize(r_full).median >= 10 ? "met" : "MISSED"),
      r_df.empty() ? "not run" : (summarize(r_df).median >= 5 ? "met" : "MISSED"),
      exact ? "yes" : "NO", s_all.median * 1e3, s_all.p99 * 1e3,
      s_all.p99 < 0.1 ? "met" : (s_all.median < 0.1 ? "median only" : "MISSED"));
  std::fflush(stdout);
  return exact ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  std::printf("voxprm_bench_sensor_stream: load average at start %s; 1 thread per side; %s\n",
              loadAverage().c_str(),
              g_wall_clock ? "wall times" : "times are the thread's CPU time");
  std::FILE* csv = nullptr;
  if (!o.csv.empty()) {
    csv = std::fopen(o.csv.c_str(), "w");
    if (csv == nullptr) usageError("--csv: cannot write " + o.csv);
    std::fprintf(csv,
                 "world,scan,moved,points,returns,site_changes,distance_changes,move_s,"
                 "integrate_s,update_s,edt_only_s,full_s,dyn_fixed_s,dyn_reinit_s\n");
  }
  int rc = 0;
  try {
    for (const std::string& w : o.worlds) rc = std::max(rc, runWorld(o, w, csv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "voxprm_bench_sensor_stream: %s\n", e.what());
    return 2;
  }
  if (csv != nullptr) std::fclose(csv);
  std::printf("load average at end %s\n", loadAverage().c_str());
  return rc;
}
