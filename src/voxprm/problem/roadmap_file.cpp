// The .vxr roadmap file and a problem's roadmap.
//
// Byte layout (version 3; version 2 had no cycle settings and no landmark section, version 1
// no neighbour rotation weight either), all integers and floats little-endian, no padding:
//   header (32 bytes): magic "VOXPRMRM" | u32 version | u32 0 | u64 payload bytes |
//                      u64 contentHash64(payload)
//   payload:
//     signature: u64 robot hash | u64 world hash | f64[6] bounds min xyz, max xyz |
//                f64 segment fraction | f64 translation weight | f64 rotation weight
//     options:   str planner | str sampler | i32 resolution | i32 relaxation | u64 seed |
//                u32 neighbors | u8 connection (0 all nearest, 1 per component) |
//                u64 batch size | u32 shortcut attempts | f64 revalidate scale |
//                f64 neighbour rotation weight (0 = the robot's) |
//                f64 cycle stretch | u32 cycle checks                          (version 3)
//     str cfg path | u64 samples drawn | u64 queries run
//     u64 V | f64[7 V] poses (x y z qx qy qz qw per vertex)
//     u64 E | u32[E] u | u32[E] v | u8[E] edge state (0 unchecked, 1 valid)
//     u32 L | f64[L V] landmark distances, L per vertex (version 3; L = 0: none)
//     u8 has voxel map; when 1: f64[3] origin | f64 voxel size | i32[3] dims | u8 metric |
//        i32 relaxation | u8 has medial distance | u8[N] flags | f32[N] distance |
//        f32[N] medial distance (when present), N = dims product
//   (str = u32 length | bytes)
// Arrays are raw blocks, so saving and loading are a few memcpy's; the checksum covers every
// payload byte, so truncation and corruption are refused before anything is parsed, and the
// parse itself checks every length against the bytes left. Landmark distances are only a
// bound for the graph search, but a wrong bound would make it miss shortest paths: loading
// checks that each moves by at most the edge's length along every edge (Roadmap::
// setLandmarks), which is what the search needs of them.
#include "voxprm/problem/roadmap_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <limits>
#include <sstream>

#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/core/memory.h"
#include "voxprm/core/timer.h"
#include "voxprm/problem/planning_setup.h"

namespace voxprm {

static_assert(std::endian::native == std::endian::little,
              "the .vxr format stores raw little-endian arrays");

namespace {

constexpr char kMagic[8] = {'V', 'O', 'X', 'P', 'R', 'M', 'R', 'M'};
constexpr std::size_t kHeaderBytes = 32;
// Stored quaternions were unit when written (to rounding); a larger deviation is damage.
constexpr double kStoredUnitTolerance = 1e-6;
// More landmarks than any setting uses is damage (and a count that the bytes left might hold).
constexpr std::uint32_t kMaxStoredLandmarks = 64;

// xxHash64's round and avalanche constants and structure (Collet), written here from the
// published description.
constexpr std::uint64_t kP1 = 0x9E3779B185EBCA87ull;
constexpr std::uint64_t kP2 = 0xC2B2AE3D27D4EB4Full;
constexpr std::uint64_t kP3 = 0x165667B19E3779F9ull;
constexpr std::uint64_t kP4 = 0x85EBCA77C2B2AE63ull;
constexpr std::uint64_t kP5 = 0x27D4EB2F165667C5ull;

std::uint64_t load64(const std::byte* p) {
  std::uint64_t w;
  std::memcpy(&w, p, 8);
  return w;
}
std::uint64_t round64(std::uint64_t acc, std::uint64_t w) {
  return std::rotl(acc + w * kP2, 31) * kP1;
}
std::uint64_t merge64(std::uint64_t h, std::uint64_t lane) {
  return (h ^ round64(0, lane)) * kP1 + kP4;
}

std::string hex(std::uint64_t h) {
  std::ostringstream s;
  s << "0x" << std::hex << std::setw(16) << std::setfill('0') << h;
  return s.str();
}

std::string num(double x) {
  std::ostringstream s;
  s << std::setprecision(10) << x;
  return s.str();
}

class Writer {
 public:
  explicit Writer(std::size_t reserve) { out_.reserve(reserve); }
  template <class T>
  void put(const T& x) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&x), sizeof(T));
  }
  template <class T>
  void putArray(std::span<const T> xs) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(xs.data()), xs.size_bytes());
  }
  /// `bytes` bytes at the end, to be filled in place.
  char* extend(std::size_t bytes) {
    const std::size_t at = out_.size();
    out_.resize(at + bytes);
    return out_.data() + at;
  }
  void putString(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size()));
    out_.append(s);
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const char* data, std::size_t size, std::string file)
      : p_(data), end_(data + size), file_(std::move(file)) {}
  [[noreturn]] void corrupt(const std::string& what) const {
    throw InputError(file_ + ": corrupt roadmap file (" + what + ")");
  }
  void need(std::size_t bytes, const char* what) const {
    if (static_cast<std::size_t>(end_ - p_) < bytes)
      corrupt(std::string(what) + " runs past the end");
  }
  template <class T>
  T get(const char* what) {
    need(sizeof(T), what);
    T x;
    std::memcpy(&x, p_, sizeof(T));
    p_ += sizeof(T);
    return x;
  }
  template <class T>
  std::vector<T> getArray(std::uint64_t n, const char* what) {
    if (n > static_cast<std::uint64_t>(end_ - p_) / sizeof(T))
      corrupt(std::string(what) + " runs past the end");
    std::vector<T> xs(n);
    if (n == 0) return xs;  // memcpy's pointers must not be null, and an empty vector's may be
    std::memcpy(xs.data(), p_, n * sizeof(T));
    p_ += n * sizeof(T);
    return xs;
  }
  /// The next `bytes` bytes, in place.
  const char* take(std::uint64_t bytes, const char* what) {
    if (bytes > static_cast<std::uint64_t>(end_ - p_))
      corrupt(std::string(what) + " runs past the end");
    const char* at = p_;
    p_ += bytes;
    return at;
  }
  std::string getString(const char* what) {
    const auto n = get<std::uint32_t>(what);
    need(n, what);
    std::string s(p_, n);
    p_ += n;
    return s;
  }
  [[nodiscard]] bool done() const { return p_ == end_; }

 private:
  const char* p_;
  const char* end_;
  std::string file_;
};

/// The file's bytes in one buffer of the right size (readFile's stream copy doubles its buffer
/// as it goes, which costs page faults on large files).
std::string readWhole(const std::filesystem::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  struct stat st {};
  if (fd < 0 || ::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    if (fd >= 0) ::close(fd);
    return readFile(file, "roadmap file");  // its messages for missing files and folders
  }
  // The bytes, the contents decoded from them and the voxel map rebuilt from those: about three
  // times the file while it loads. (Any size passes the memory limit: the file was written
  // under it; an address-space limit may still refuse it.)
  try {
    const auto size = static_cast<std::uint64_t>(st.st_size);
    requireMemory(3 * size, std::numeric_limits<std::uint64_t>::max(),
                  "roadmap file '" + file.string() + "'", "three times its " + formatBytes(size));
  } catch (...) {
    ::close(fd);
    throw;
  }
  std::string bytes(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = ::read(fd, bytes.data() + got, bytes.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  bytes.resize(got);
  return bytes;
}

/// Removes `<file>.tmp.<pid>[.<n>]` files left by writers that were killed (writeFileAtomic's
/// temporary names): only those whose process no longer exists, so a live writer's stays.
void removeStaleTemporaries(const std::filesystem::path& file) {
  const auto dir = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  const std::string prefix = file.filename().string() + ".tmp.";
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const std::string digits = rest.substr(0, rest.find('.'));
    const std::string call = digits.size() < rest.size() ? rest.substr(digits.size() + 1) : "0";
    auto number = [](const std::string& t, std::size_t most) {
      return !t.empty() && t.size() <= most &&
             t.find_first_not_of("0123456789") == std::string::npos;
    };
    if (!number(digits, 9) || !number(call, 20)) continue;
    const auto pid = static_cast<pid_t>(std::stol(digits));
    if (::kill(pid, 0) != 0 && errno == ESRCH) std::filesystem::remove(entry.path(), ec);
  }
}

}  // namespace

std::uint64_t contentHash64(std::span<const std::byte> bytes) {
  const std::byte* p = bytes.data();
  const std::size_t n = bytes.size();
  const std::byte* const end = p + n;
  std::uint64_t h;
  if (n >= 32) {
    std::uint64_t v1 = kP1 + kP2, v2 = kP2, v3 = 0, v4 = 0 - kP1;
    const std::byte* const limit = end - 32;
    do {
      v1 = round64(v1, load64(p));
      v2 = round64(v2, load64(p + 8));
      v3 = round64(v3, load64(p + 16));
      v4 = round64(v4, load64(p + 24));
      p += 32;
    } while (p <= limit);
    h = std::rotl(v1, 1) + std::rotl(v2, 7) + std::rotl(v3, 12) + std::rotl(v4, 18);
    h = merge64(merge64(merge64(merge64(h, v1), v2), v3), v4);
  } else {
    h = kP5;
  }
  h += static_cast<std::uint64_t>(n);
  for (; p + 8 <= end; p += 8) h = std::rotl(h ^ round64(0, load64(p)), 27) * kP1 + kP4;
  if (p + 4 <= end) {
    std::uint32_t w;
    std::memcpy(&w, p, 4);
    h = std::rotl(h ^ (static_cast<std::uint64_t>(w) * kP1), 23) * kP2 + kP3;
    p += 4;
  }
  for (; p < end; ++p)
    h = std::rotl(h ^ (static_cast<std::uint64_t>(std::to_integer<std::uint8_t>(*p)) * kP5), 11) *
        kP1;
  h ^= h >> 33;
  h *= kP2;
  h ^= h >> 29;
  h *= kP3;
  h ^= h >> 32;
  return h;
}

std::uint64_t meshHash(const TriangleMesh& mesh) {
  Writer w(mesh.vertices.size() * 24 + mesh.triangles.size() * 12 + 16);
  w.put(static_cast<std::uint64_t>(mesh.vertices.size()));
  for (const Vec3& v : mesh.vertices) {
    w.put(v.x());
    w.put(v.y());
    w.put(v.z());
  }
  w.put(static_cast<std::uint64_t>(mesh.triangles.size()));
  for (const auto& t : mesh.triangles) w.put(t);
  return contentHash64(std::as_bytes(std::span(w.bytes().data(), w.bytes().size())));
}

ProblemSignature problemSignature(const Problem& problem, const CollisionChecker& checker) {
  const Se3Space& space = checker.space();
  return ProblemSignature{.robot_hash = meshHash(problem.robot),
                          .world_hash = meshHash(problem.world),
                          .bounds = space.bounds(),
                          .segment_fraction = space.segmentFraction(),
                          .translation_weight = space.weights().translation,
                          .rotation_weight = space.weights().rotation};
}

void requireSameProblem(const std::filesystem::path& file, const ProblemSignature& stored,
                        const ProblemSignature& problem) {
  const std::string prefix = file.string() + ": built for a different ";
  if (stored.world_hash != problem.world_hash)
    throw InputError(prefix + "world mesh (hash " + hex(stored.world_hash) +
                     " != " + hex(problem.world_hash) + ")");
  if (stored.robot_hash != problem.robot_hash)
    throw InputError(prefix + "robot mesh (hash " + hex(stored.robot_hash) +
                     " != " + hex(problem.robot_hash) + ")");
  auto box = [](const Aabb& b) {
    return "[" + num(b.min.x()) + " " + num(b.min.y()) + " " + num(b.min.z()) + "] - [" +
           num(b.max.x()) + " " + num(b.max.y()) + " " + num(b.max.z()) + "]";
  };
  if (stored.bounds.min != problem.bounds.min || stored.bounds.max != problem.bounds.max)
    throw InputError(prefix + "volume (bounds " + box(stored.bounds) +
                     " != " + box(problem.bounds) + ")");
  if (stored.segment_fraction != problem.segment_fraction)
    throw InputError(prefix + "motion resolution (" + num(stored.segment_fraction) +
                     " != " + num(problem.segment_fraction) + ")");
  if (stored.translation_weight != problem.translation_weight ||
      stored.rotation_weight != problem.rotation_weight)
    throw InputError(prefix + "SE(3) metric (weights " + num(stored.translation_weight) + " " +
                     num(stored.rotation_weight) + " != " + num(problem.translation_weight) + " " +
                     num(problem.rotation_weight) + ")");
}

void writeRoadmapFile(const std::filesystem::path& file, const RoadmapFile& c,
                      std::uint32_t version) {
  VOXPRM_DEMAND(version == kRoadmapFileVersion ||
                    (version == kOldestRoadmapFileVersion && c.options.cycle_stretch == 0.0),
                "roadmap file version not writable");
  VOXPRM_DEMAND(c.landmark_distances.size() == std::size_t{c.landmark_count} * c.poses.size(),
                "landmark distances of another size");
  const bool v3 = version >= 3;
  const std::size_t voxels = c.voxel_map ? c.voxel_map->flags.size() : 0;
  Writer w(kHeaderBytes + 512 + c.cfg_path.size() + c.options.sampler.size() + c.poses.size() * 56 +
           c.edges.size() * 9 + voxels * 9 + (v3 ? c.landmark_distances.size() * 8 : 0));
  w.putArray(std::span<const char>(kMagic, 8));
  w.put(version);
  w.put(std::uint32_t{0});
  w.put(std::uint64_t{0});  // payload bytes, set below
  w.put(std::uint64_t{0});  // checksum, set below

  const ProblemSignature& s = c.signature;
  w.put(s.robot_hash);
  w.put(s.world_hash);
  for (int i = 0; i < 3; ++i) w.put(s.bounds.min[i]);
  for (int i = 0; i < 3; ++i) w.put(s.bounds.max[i]);
  w.put(s.segment_fraction);
  w.put(s.translation_weight);
  w.put(s.rotation_weight);

  const RoadmapOptions& o = c.options;
  w.putString(o.planner);
  w.putString(o.sampler);
  w.put(static_cast<std::int32_t>(o.resolution));
  w.put(static_cast<std::int32_t>(o.relaxation));
  w.put(static_cast<std::uint64_t>(o.seed));
  w.put(static_cast<std::uint32_t>(o.neighbors));
  w.put(static_cast<std::uint8_t>(o.connection == ConnectionStrategy::kAllNearest ? 0 : 1));
  w.put(static_cast<std::uint64_t>(o.batch_size));
  w.put(static_cast<std::uint32_t>(o.shortcut_attempts));
  w.put(o.revalidate_scale);
  w.put(o.neighbor_rotation_weight);
  if (v3) {
    w.put(o.cycle_stretch);
    w.put(static_cast<std::uint32_t>(o.cycle_checks));
  }
  w.putString(c.cfg_path);
  w.put(c.samples_drawn);
  w.put(c.queries_run);

  // Written in place, no temporary arrays (on large roadmaps page faults dominate); memcpy
  // because the arrays are not aligned in the file.
  w.put(static_cast<std::uint64_t>(c.poses.size()));
  char* d = w.extend(56 * c.poses.size());
  for (const Pose& x : c.poses) {
    const double v[7] = {x.p.x(), x.p.y(), x.p.z(), x.q.x(), x.q.y(), x.q.z(), x.q.w()};
    std::memcpy(d, v, sizeof v);
    d += sizeof v;
  }
  const std::size_t e = c.edges.size();
  w.put(static_cast<std::uint64_t>(e));
  char* us = w.extend(4 * e);
  for (const RoadmapEdge& edge : c.edges) us = static_cast<char*>(std::memcpy(us, &edge.u, 4)) + 4;
  char* vs = w.extend(4 * e);
  for (const RoadmapEdge& edge : c.edges) vs = static_cast<char*>(std::memcpy(vs, &edge.v, 4)) + 4;
  char* states = w.extend(e);
  for (const RoadmapEdge& edge : c.edges) *states++ = static_cast<char>(edge.state);
  if (v3) {
    w.put(static_cast<std::uint32_t>(c.landmark_count));
    w.putArray(std::span<const double>(c.landmark_distances));
  }

  w.put(static_cast<std::uint8_t>(c.voxel_map ? 1 : 0));
  if (c.voxel_map) {
    const StoredVoxelMap& m = *c.voxel_map;
    for (int i = 0; i < 3; ++i) w.put(m.origin_world[i]);
    w.put(m.voxel_size_m);
    for (int i = 0; i < 3; ++i) w.put(static_cast<std::int32_t>(m.dims[i]));
    w.put(static_cast<std::uint8_t>(m.metric));
    w.put(static_cast<std::int32_t>(m.relaxation));
    w.put(static_cast<std::uint8_t>(m.medial_distance_m.empty() ? 0 : 1));
    w.putArray(std::span<const std::uint8_t>(m.flags));
    w.putArray(std::span<const float>(m.distance_m));
    w.putArray(std::span<const float>(m.medial_distance_m));
  }

  std::string& bytes = w.bytes();
  const std::uint64_t payload = bytes.size() - kHeaderBytes;
  const std::uint64_t checksum = contentHash64(
      std::as_bytes(std::span(bytes.data() + kHeaderBytes, static_cast<std::size_t>(payload))));
  std::memcpy(bytes.data() + 16, &payload, 8);
  std::memcpy(bytes.data() + 24, &checksum, 8);
  writeFileAtomic(file, bytes);
  removeStaleTemporaries(file);
}

RoadmapFile readRoadmapFile(const std::filesystem::path& file) {
  const std::string name = file.string();
  const std::string bytes = readWhole(file);
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw InputError(name + ": not a voxprm roadmap file (bad magic)");
  if (bytes.size() < kHeaderBytes)
    throw InputError(name + ": truncated roadmap file (" + std::to_string(bytes.size()) +
                     " bytes, expected at least " + std::to_string(kHeaderBytes) + ")");
  std::uint32_t version;
  std::uint64_t payload, checksum;
  std::memcpy(&version, bytes.data() + 8, 4);
  std::memcpy(&payload, bytes.data() + 16, 8);
  std::memcpy(&checksum, bytes.data() + 24, 8);
  if (version < kOldestRoadmapFileVersion || version > kRoadmapFileVersion)
    throw InputError(name + ": roadmap file version " + std::to_string(version) +
                     " is not supported (this voxprm reads versions " +
                     std::to_string(kOldestRoadmapFileVersion) + " and " +
                     std::to_string(kRoadmapFileVersion) + ")");
  const std::uint64_t have = bytes.size() - kHeaderBytes;
  if (have != payload) {
    const std::string what = have < payload ? "truncated" : "corrupt";
    throw InputError(name + ": " + what + " roadmap file (" + std::to_string(bytes.size()) +
                     " bytes, expected " + std::to_string(payload + kHeaderBytes) + ")");
  }
  const char* data = bytes.data() + kHeaderBytes;
  if (contentHash64(std::as_bytes(std::span(data, static_cast<std::size_t>(payload)))) != checksum)
    throw InputError(name + ": corrupt roadmap file (checksum mismatch)");

  Reader r(data, static_cast<std::size_t>(payload), name);
  RoadmapFile c;
  c.version = version;
  const bool v3 = version >= 3;
  ProblemSignature& s = c.signature;
  s.robot_hash = r.get<std::uint64_t>("signature");
  s.world_hash = r.get<std::uint64_t>("signature");
  for (int i = 0; i < 3; ++i) s.bounds.min[i] = r.get<double>("signature");
  for (int i = 0; i < 3; ++i) s.bounds.max[i] = r.get<double>("signature");
  s.segment_fraction = r.get<double>("signature");
  s.translation_weight = r.get<double>("signature");
  s.rotation_weight = r.get<double>("signature");

  RoadmapOptions& o = c.options;
  o.planner = r.getString("options");
  o.sampler = r.getString("options");
  o.resolution = r.get<std::int32_t>("options");
  o.relaxation = r.get<std::int32_t>("options");
  o.seed = r.get<std::uint64_t>("options");
  o.neighbors = r.get<std::uint32_t>("options");
  const auto connection = r.get<std::uint8_t>("options");
  if (connection > 1) r.corrupt("connection strategy " + std::to_string(connection));
  o.connection =
      connection == 0 ? ConnectionStrategy::kAllNearest : ConnectionStrategy::kPerComponent;
  o.batch_size = static_cast<std::size_t>(r.get<std::uint64_t>("options"));
  o.shortcut_attempts = r.get<std::uint32_t>("options");
  o.revalidate_scale = r.get<double>("options");
  o.neighbor_rotation_weight = r.get<double>("options");
  if (!validNeighborRotationWeight(o.neighbor_rotation_weight)) {
    std::ostringstream m;
    m << "neighbour rotation weight " << o.neighbor_rotation_weight;
    r.corrupt(m.str());
  }
  if (v3) {
    o.cycle_stretch = r.get<double>("options");
    o.cycle_checks = r.get<std::uint32_t>("options");
    if (!(o.cycle_stretch == 0.0 || (o.cycle_stretch >= 1.0 && std::isfinite(o.cycle_stretch))))
      r.corrupt("cycle stretch " + num(o.cycle_stretch));
  } else {
    o.cycle_stretch = 0.0;  // built without
  }
  c.cfg_path = r.getString("cfg path");
  c.samples_drawn = r.get<std::uint64_t>("counters");
  c.queries_run = r.get<std::uint64_t>("counters");

  const auto vertices = r.get<std::uint64_t>("vertices");
  if (vertices >= UINT32_MAX) r.corrupt("vertex count " + std::to_string(vertices));
  const char* poses = r.take(56 * vertices, "poses");
  c.poses.resize(vertices);
  for (Pose& x : c.poses) {
    double d[7];
    std::memcpy(d, poses, sizeof d);
    poses += sizeof d;
    x.p = Vec3(d[0], d[1], d[2]);
    x.q = Quat(d[6], d[3], d[4], d[5]);  // Eigen's (w, x, y, z) constructor
    const auto v = static_cast<std::size_t>(&x - c.poses.data());
    if (!x.p.allFinite() || !x.q.coeffs().allFinite())
      r.corrupt("vertex " + std::to_string(v) + " has a non-finite pose");
    if (!(std::abs(x.q.norm() - 1.0) <= kStoredUnitTolerance))
      r.corrupt("vertex " + std::to_string(v) + " has a quaternion of norm " + num(x.q.norm()));
  }
  const auto e = r.get<std::uint64_t>("edges");
  if (e > UINT32_MAX * std::uint64_t{64}) r.corrupt("edge count " + std::to_string(e));
  const char* us = r.take(4 * e, "edges");
  const char* vs = r.take(4 * e, "edges");
  const char* states = r.take(e, "edges");
  c.edges.resize(e);
  for (std::size_t i = 0; i < e; ++i) {
    RoadmapEdge& edge = c.edges[i];
    std::memcpy(&edge.u, us + 4 * i, 4);
    std::memcpy(&edge.v, vs + 4 * i, 4);
    const auto state = static_cast<std::uint8_t>(states[i]);
    if (!(edge.u < edge.v && edge.v < vertices))
      r.corrupt("edge " + std::to_string(edge.u) + "-" + std::to_string(edge.v) + " of " +
                std::to_string(vertices) + " vertices");
    if (state > 1) r.corrupt("edge state " + std::to_string(state));
    edge.state = static_cast<EdgeState>(state);
  }
  {  // a roadmap has each edge once: sorted keys find a repeat in O(E log E)
    std::vector<std::uint64_t> keys(e);
    for (std::size_t i = 0; i < e; ++i) keys[i] = std::uint64_t{c.edges[i].u} << 32 | c.edges[i].v;
    std::sort(keys.begin(), keys.end());
    const auto rep = std::adjacent_find(keys.begin(), keys.end());
    if (rep != keys.end())
      r.corrupt("edge " + std::to_string(*rep >> 32) + "-" + std::to_string(*rep & 0xFFFFFFFFu) +
                " repeated");
  }
  if (v3) {
    const auto count = r.get<std::uint32_t>("landmarks");
    if (count > 0) {
      if (count > kMaxStoredLandmarks) r.corrupt("landmark count " + std::to_string(count));
      c.landmark_count = count;
      c.landmark_distances = r.getArray<double>(std::uint64_t{count} * vertices, "landmarks");
    }
  }

  if (r.get<std::uint8_t>("voxel map") != 0) {
    StoredVoxelMap m;
    for (int i = 0; i < 3; ++i) m.origin_world[i] = r.get<double>("voxel map");
    m.voxel_size_m = r.get<double>("voxel map");
    for (int i = 0; i < 3; ++i) m.dims[i] = r.get<std::int32_t>("voxel map");
    const auto metric = r.get<std::uint8_t>("voxel map");
    if (metric > 1) r.corrupt("voxel metric " + std::to_string(metric));
    m.metric = static_cast<Metric>(metric);
    m.relaxation = r.get<std::int32_t>("voxel map");
    const bool medial = r.get<std::uint8_t>("voxel map") != 0;
    if ((m.dims.array() < 1).any() || !(m.voxel_size_m > 0.0) || !std::isfinite(m.voxel_size_m) ||
        !m.origin_world.allFinite())
      r.corrupt("voxel grid " + std::to_string(m.dims.x()) + " x " + std::to_string(m.dims.y()) +
                " x " + std::to_string(m.dims.z()) + ", origin " + num(m.origin_world.x()) + " " +
                num(m.origin_world.y()) + " " + num(m.origin_world.z()) + ", voxel size " +
                num(m.voxel_size_m));
    // Saturated: three int32 factors can overflow 64 bits, which would wrap to a small count
    // that the bytes left could hold.
    const std::uint64_t xy =
        static_cast<std::uint64_t>(m.dims.x()) * static_cast<std::uint64_t>(m.dims.y());
    const auto z = static_cast<std::uint64_t>(m.dims.z());
    const std::uint64_t n = xy > UINT64_MAX / z ? UINT64_MAX : xy * z;
    m.flags = r.getArray<std::uint8_t>(n, "voxel flags");
    m.distance_m = r.getArray<float>(n, "voxel distance");
    if (medial) m.medial_distance_m = r.getArray<float>(n, "voxel medial distance");
    c.voxel_map = std::move(m);
  }
  if (!r.done()) r.corrupt("bytes after the last section");
  return c;
}

ProblemRoadmap::ProblemRoadmap(const Problem& problem, const RoadmapOptions& options)
    : problem_(problem), options_(options) {
  const Stopwatch watch;
  requireThreadCount("threads", options_.threads);
  (void)prmVariant(options_.planner);  // fail before the voxel map is built
  mesh_ = std::make_unique<MeshChecker>(problem.robot, problem.world, Se3Space(problem.bounds));
  requireValidStartGoal(problem, *mesh_);
  signature_ = problemSignature(problem, *mesh_);
  prepare(nullptr);
  preprocess_s_ = watch.seconds();
}

ProblemRoadmap::ProblemRoadmap(const Problem& problem, RoadmapFile contents,
                               const std::filesystem::path& file, unsigned threads)
    : problem_(problem), options_(contents.options) {
  const Stopwatch watch;
  requireThreadCount("threads", threads);
  options_.threads = threads;
  mesh_ = std::make_unique<MeshChecker>(problem.robot, problem.world, Se3Space(problem.bounds));
  signature_ = problemSignature(problem, *mesh_);
  requireSameProblem(file, contents.signature, signature_);
  std::shared_ptr<const VoxelMap> prebuilt;
  const std::string corrupt = file.string() + ": corrupt roadmap file (";
  if (contents.voxel_map) {
    StoredVoxelMap& m = *contents.voxel_map;
    try {
      const GridGeometry grid(m.origin_world, m.voxel_size_m, m.dims);
      prebuilt = std::make_shared<const VoxelMap>(VoxelMap::fromFields(
          grid, m.metric, m.relaxation, m.flags, m.distance_m, m.medial_distance_m));
    } catch (const InputError& e) {
      throw InputError(corrupt + e.what() + ")");
    }
    m = {};  // the map now holds its own copy
  }
  try {
    prepare(prebuilt);
  } catch (const InputError& e) {
    throw InputError(corrupt + "stored settings: " + e.what() + ")");
  }
  planner_->restore(contents.poses, contents.edges, contents.samples_drawn, contents.queries_run);
  if (contents.landmark_count > 0 &&
      !planner_->adoptLandmarks(contents.landmark_count, std::move(contents.landmark_distances)))
    throw InputError(corrupt + "landmark distances that do not fit its edges)");
  preprocess_s_ = watch.seconds();
}

ProblemRoadmap::~ProblemRoadmap() = default;

void ProblemRoadmap::prepare(const std::shared_ptr<const VoxelMap>& prebuilt) {
  const RoadmapOptions& o = options_;
  requireVoxelSettings(o.resolution, o.relaxation);
  const PrmVariant variant = prmVariant(o.planner);
  SamplerContext context{
      *mesh_,       problem_.robot, problem_.world, o.threads, {problem_.start.p, problem_.goal.p},
      o.resolution, o.relaxation};
  context.prebuilt_map = prebuilt;
  prepared_ = prepareSampler(o.sampler, context);
  bound_.emplace(prepared_, *mesh_);
  PlannerConfig config;
  config.threads = o.threads;
  config.seed = o.seed;
  config.neighbors = o.neighbors;
  config.connection = o.connection;
  config.batch_size = o.batch_size;
  config.shortcut_attempts = o.shortcut_attempts;
  config.revalidate_scale = o.revalidate_scale;
  config.neighbor_rotation_weight = o.neighbor_rotation_weight;
  config.cycle_stretch = o.cycle_stretch;
  config.cycle_checks = o.cycle_checks;
  config.progress = o.progress;
  planner_ =
      std::make_unique<RoadmapPlanner>(variant, bound_->checker(), bound_->allocator(), config);
}

RoadmapFile ProblemRoadmap::contents() const {
  RoadmapFile c;
  c.signature = signature_;
  c.options = options_;
  if (!problem_.cfg_path.empty()) {
    std::error_code ec;
    const auto abs = std::filesystem::absolute(problem_.cfg_path, ec);
    c.cfg_path = (ec ? problem_.cfg_path : abs).lexically_normal().string();
  }
  const RoadmapBuilder& b = planner_->builder();
  c.samples_drawn = b.samplesDrawn();
  c.queries_run = b.queriesRun();
  const Roadmap& map = b.roadmap();
  c.poses.reserve(map.vertexCount());
  for (std::uint32_t v = 0; v < map.vertexCount(); ++v) c.poses.push_back(map.pose(v));
  c.edges = planner_->edges();
  if (map.landmarkCount() > 0 && map.landmarkCoverage() == map.vertexCount()) {
    c.landmark_count = map.landmarkCount();
    c.landmark_distances = map.landmarkDistances();
  }
  if (prepared_.voxel_map) {
    const VoxelMap& vm = *prepared_.voxel_map;
    StoredVoxelMap m;
    m.origin_world = vm.grid().origin();
    m.voxel_size_m = vm.voxelSize();
    m.dims = vm.grid().dims();
    m.metric = vm.metric();
    m.relaxation = vm.relaxation();
    m.flags.assign(vm.flags().begin(), vm.flags().end());
    m.distance_m.assign(vm.distance().begin(), vm.distance().end());
    m.medial_distance_m.assign(vm.medialDistance().begin(), vm.medialDistance().end());
    c.voxel_map = std::move(m);
  }
  return c;
}

void ProblemRoadmap::save(const std::filesystem::path& file) const {
  // The file carries the graph search's landmarks, so that loading needs no Dijkstra passes:
  // computed now unless they cover every vertex (a cache of the roadmap's, hence const).
  planner_->completeLandmarks();
  // The contents are gathered (a copy of the roadmap and of the voxel map), then encoded into
  // one buffer of about the same size: both are checked before either is made.
  const Roadmap& map = planner_->builder().roadmap();
  const std::uint64_t vertices = map.vertexCount(), edges = map.edgeCount();
  std::uint64_t voxel_bytes = 0;
  if (prepared_.voxel_map)
    voxel_bytes = 5 * static_cast<std::uint64_t>(prepared_.voxel_map->flags().size()) +
                  4 * static_cast<std::uint64_t>(prepared_.voxel_map->medialDistance().size());
  const std::uint64_t landmark_bytes = 8 * std::uint64_t{map.landmarkCount()} * vertices;
  requireMemory(
      2 * (sizeof(Pose) * vertices + sizeof(RoadmapEdge) * edges + voxel_bytes + landmark_bytes),
      kDefaultMemoryLimitBytes, "roadmap file",
      std::to_string(vertices) + " vertices, " + std::to_string(edges) + " edges" +
          (prepared_.voxel_map ? " and the voxel map" : ""));
  writeRoadmapFile(file, contents());
}

std::unique_ptr<ProblemRoadmap> ProblemRoadmap::load(const std::filesystem::path& file,
                                                     const Problem& problem, unsigned threads) {
  return std::make_unique<ProblemRoadmap>(problem, readRoadmapFile(file), file, threads);
}

}  // namespace voxprm
