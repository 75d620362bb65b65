#include "voxprm/problem/problem.h"

#include <charconv>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/geometry/mesh_io.h"

namespace voxprm {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// The keys this reader understands; everything else is reported as unknown.
const std::map<std::string, bool>& problemKeys() {  // key -> required
  static const std::map<std::string, bool> keys = [] {
    std::map<std::string, bool> k{{"robot", true},      {"world", true},
                                  {"name", false},      {"sampler", false},
                                  {"objective", false}, {"objective.threshold", false}};
    for (const char* pose : {"start", "goal"}) {
      for (const char* c : {".x", ".y", ".z", ".theta", ".axis.x", ".axis.y", ".axis.z"})
        k[std::string(pose) + c] = true;
    }
    for (const char* b : {"volume.min", "volume.max"})
      for (const char* c : {".x", ".y", ".z"}) k[std::string(b) + c] = true;
    return k;
  }();
  return keys;
}

class Entries {
 public:
  Entries(const std::vector<CfgEntry>& entries, const std::string& name) : name_(name) {
    for (const auto& e : entries) by_key_[e.section + "." + e.key] = &e;
  }
  const CfgEntry* find(const std::string& section, const std::string& key) const {
    const auto it = by_key_.find(section + "." + key);
    return it == by_key_.end() ? nullptr : it->second;
  }
  const CfgEntry& require(const std::string& section, const std::string& key) const {
    const CfgEntry* e = find(section, key);
    if (e == nullptr)
      throw InputError(name_ + ": missing required key '" + key + "' in [" + section + "]");
    return *e;
  }
  double number(const CfgEntry& e) const {
    double v = 0;
    const char* b = e.value.data();
    const char* end = b + e.value.size();
    const auto [ptr, ec] = std::from_chars(b, end, v);
    if (e.value.empty() || ec != std::errc() || ptr != end)
      throw InputError(where(e) + "key '" + e.key + "' has a non-numeric value '" + e.value + "'");
    if (!std::isfinite(v))
      throw InputError(where(e) + "key '" + e.key + "' must be finite, not '" + e.value + "'");
    return v;
  }
  double number(const std::string& section, const std::string& key) const {
    return number(require(section, key));
  }
  std::string where(const CfgEntry& e) const { return name_ + ":" + std::to_string(e.line) + ": "; }

 private:
  std::string name_;
  std::map<std::string, const CfgEntry*> by_key_;
};

Pose readPose(const Entries& in, const std::string& which) {
  Pose x;
  x.p = Vec3(in.number("problem", which + ".x"), in.number("problem", which + ".y"),
             in.number("problem", which + ".z"));
  const double theta = in.number("problem", which + ".theta");
  const Vec3 axis(in.number("problem", which + ".axis.x"), in.number("problem", which + ".axis.y"),
                  in.number("problem", which + ".axis.z"));
  if (axis.norm() < 1e-9) {
    const CfgEntry& e = in.require("problem", which + ".axis.x");
    throw InputError(in.where(e) + "rotation axis '" + which + ".axis' is zero");
  }
  x.q = axisAngle(axis, theta);
  return x;
}

}  // namespace

std::vector<CfgEntry> parseCfg(const std::string& text, const std::string& name) {
  if (const auto nul = text.find('\0'); nul != std::string::npos)
    throw InputError(name + ": not a text cfg file (binary data at byte " + std::to_string(nul) +
                     ")");
  std::vector<CfgEntry> out;
  // Each key's first line. A key is its section and name ("problem.start.x"), as boost's config
  // parser names it. OMPL.app declares every [problem] and [benchmark] key it reads, and
  // boost::program_options::store refuses a declared key given twice; a key it does not read is
  // refused here too (one value of two would be ignored either way). [planner] keys are a list
  // (OMPL.app's benchmark adds a planner once for each of its lines), so they may repeat.
  std::map<std::string, int> first_line;
  std::istringstream in(text);
  std::string raw, section;
  int line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#' || line[0] == ';') continue;
    if (line.front() == '[') {
      if (line.back() != ']' || line.size() < 3)
        throw InputError(name + ":" + std::to_string(line_no) + ": malformed section header '" +
                         line + "'");
      section = trim(line.substr(1, line.size() - 2));
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos)
      throw InputError(name + ":" + std::to_string(line_no) + ": expected 'key = value', got '" +
                       line + "'");
    CfgEntry e{section, trim(line.substr(0, eq)), trim(line.substr(eq + 1)), line_no};
    if (e.key.empty())
      throw InputError(name + ":" + std::to_string(line_no) + ": empty key in '" + line + "'");
    if (const auto [it, fresh] = first_line.emplace(section + "." + e.key, line_no);
        !fresh && section != "planner")
      throw InputError(name + ":" + std::to_string(line_no) + ": key '" + e.key +
                       "' repeats line " + std::to_string(it->second));
    out.push_back(std::move(e));
  }
  return out;
}

Quat axisAngle(const Vec3& axis, double theta) {
  // stableNorm: norm() overflows to inf for components near 1e200, which gave a non-unit
  // quaternion (found by fuzz/cfg_parse).
  const double norm = axis.stableNorm();
  VOXPRM_DEMAND(norm > 0, "axisAngle: zero axis");
  // OMPL's SO3StateSpace::StateType::setAxisAngle.
  const double s = std::sin(theta / 2.0) / norm;
  return Quat(std::cos(theta / 2.0), axis.x() * s, axis.y() * s, axis.z() * s);
}

Problem problemFromCfg(const std::vector<CfgEntry>& entries, const std::string& cfg_name,
                       const std::filesystem::path& base_dir) {
  Entries in(entries, cfg_name);
  Problem pb;
  for (const auto& e : entries) {
    if (e.section == "problem") {
      if (!problemKeys().contains(e.key))
        pb.warnings.push_back(in.where(e) + "unknown key '" + e.key + "' in [problem]");
    } else if (e.section == "benchmark") {
      if (e.key != "time_limit" && e.key != "mem_limit" && e.key != "run_count")
        pb.warnings.push_back(in.where(e) + "unknown key '" + e.key + "' in [benchmark]");
    } else if (e.section == "planner") {
      pb.planners.push_back(e.key);
    } else {
      pb.warnings.push_back(in.where(e) + "unknown section [" + e.section + "] (key '" + e.key +
                            "')");
    }
  }
  const CfgEntry* name = in.find("problem", "name");
  pb.name =
      name && !name->value.empty() ? name->value : std::filesystem::path(cfg_name).stem().string();
  if (const CfgEntry* s = in.find("problem", "sampler")) pb.sampler_hint = s->value;

  pb.start = readPose(in, "start");
  pb.goal = readPose(in, "goal");
  for (int i = 0; i < 3; ++i) {
    static constexpr const char* kAxis[] = {"x", "y", "z"};
    const CfgEntry& lo = in.require("problem", std::string("volume.min.") + kAxis[i]);
    const CfgEntry& hi = in.require("problem", std::string("volume.max.") + kAxis[i]);
    pb.volume_cfg.min[i] = in.number(lo);
    pb.volume_cfg.max[i] = in.number(hi);
    if (pb.volume_cfg.min[i] >= pb.volume_cfg.max[i])
      throw InputError(in.where(hi) + "volume.min." + kAxis[i] + " = " + lo.value +
                       " is not below volume.max." + kAxis[i] + " = " + hi.value);
  }
  // OMPL.app grows the position bounds to contain start and goal.
  pb.bounds = pb.volume_cfg;
  pb.bounds.extend(pb.start.p);
  pb.bounds.extend(pb.goal.p);

  if (const CfgEntry* t = in.find("benchmark", "time_limit")) {
    pb.time_limit_s = in.number(*t);
    if (pb.time_limit_s <= 0)
      throw InputError(in.where(*t) + "key 'time_limit' must be positive, not '" + t->value + "'");
  }
  if (const CfgEntry* r = in.find("benchmark", "run_count")) {
    const double v = in.number(*r);
    if (v < 1 || v != std::floor(v) || v > 1e6)
      throw InputError(in.where(*r) + "key 'run_count' must be a positive integer, not '" +
                       r->value + "'");
    pb.run_count = static_cast<int>(v);
  }

  const CfgEntry& robot = in.require("problem", "robot");
  const CfgEntry& world = in.require("problem", "world");
  if (robot.value.empty()) throw InputError(in.where(robot) + "key 'robot' is empty");
  if (world.value.empty()) throw InputError(in.where(world) + "key 'world' is empty");
  pb.robot_path = base_dir / robot.value;
  pb.world_path = base_dir / world.value;

  LoadedMesh r = loadMesh(pb.robot_path);
  pb.robot_reference = r.vertex_mean;
  pb.robot = r.mesh.translated(-r.vertex_mean);
  pb.robot_degenerate_dropped = r.degenerate_dropped;
  LoadedMesh w = loadMesh(pb.world_path);
  pb.world = std::move(w.mesh);
  pb.world_degenerate_dropped = w.degenerate_dropped;
  return pb;
}

Problem loadProblem(const std::filesystem::path& cfg) {
  const std::string text = readFile(cfg, "problem file");
  Problem pb = problemFromCfg(parseCfg(text, cfg.string()), cfg.string(), cfg.parent_path());
  pb.cfg_path = cfg;
  return pb;
}

std::vector<Pose> readPath(const std::filesystem::path& file) {
  const std::string name = file.string();
  const std::string text = readFile(file, "path file");
  if (const auto nul = text.find('\0'); nul != std::string::npos)
    throw InputError(name + ": not a text path file (binary data at byte " + std::to_string(nul) +
                     ")");
  std::istringstream in(text);
  std::string line;
  std::vector<Pose> path;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    std::istringstream ls(line);
    double v[7];
    for (double& x : v) {
      std::string tok;
      if (!(ls >> tok))
        throw InputError(name + ":" + std::to_string(line_no) +
                         ": expected 7 numbers 'x y z qx qy qz qw', got '" + trim(line) + "'");
      const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), x);
      if (ec != std::errc() || ptr != tok.data() + tok.size() || !std::isfinite(x))
        throw InputError(name + ":" + std::to_string(line_no) + ": bad number '" + tok + "'");
    }
    std::string extra;
    if (ls >> extra)
      throw InputError(name + ":" + std::to_string(line_no) +
                       ": expected 7 numbers 'x y z qx qy qz qw', got '" + trim(line) + "'");
    Quat q(v[6], v[3], v[4], v[5]);
    const double n = q.norm();
    if (std::abs(n - 1.0) > 1e-3)
      throw InputError(name + ":" + std::to_string(line_no) + ": quaternion norm " +
                       std::to_string(n) + " is not 1");
    q.coeffs() /= n;
    path.push_back(Pose{Vec3(v[0], v[1], v[2]), q});
  }
  if (path.empty()) throw InputError("path file '" + name + "' has no states");
  return path;
}

void writePath(const std::filesystem::path& file, const std::vector<Pose>& path) {
  std::ostringstream out;
  out << std::setprecision(17);
  for (const Pose& x : path)
    out << x.p.x() << ' ' << x.p.y() << ' ' << x.p.z() << ' ' << x.q.x() << ' ' << x.q.y() << ' '
        << x.q.z() << ' ' << x.q.w() << '\n';
  writeFileAtomic(file, out.str());
}

}  // namespace voxprm
