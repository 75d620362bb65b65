#include "voxprm/sensor/scan_set.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <system_error>

#include "voxprm/core/error.h"
#include "voxprm/sensor/text_scan.h"

namespace voxprm {
namespace {

namespace fs = std::filesystem;
using sensor_detail::numberText;

bool isScanExtension(const fs::path& file) {
  std::string ext = file.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".ply" || ext == ".pcd" || ext == ".bin";
}

}  // namespace

std::optional<double> timestampInName(const fs::path& file) {
  const std::string stem = file.stem().string();
  const auto us = stem.rfind('_');
  const std::string part = us == std::string::npos ? stem : stem.substr(us + 1);
  const auto dot = part.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == part.size()) return std::nullopt;
  for (std::size_t i = 0; i < part.size(); ++i)
    if (i != dot && !std::isdigit(static_cast<unsigned char>(part[i]))) return std::nullopt;
  double t = 0;
  if (!sensor_detail::parseDouble(part, t) || !std::isfinite(t)) return std::nullopt;
  return t;
}

std::vector<fs::path> listScanFiles(const fs::path& folder, std::uint64_t* other_files) {
  const std::string name = folder.string();
  std::error_code ec;
  const auto st = fs::status(folder, ec);
  if (!fs::exists(st)) throw InputError("cannot read scan folder '" + name + "': no such folder");
  if (!fs::is_directory(st))
    throw InputError("cannot read scan folder '" + name + "': not a folder");
  std::vector<fs::path> scans;
  std::uint64_t others = 0;
  fs::directory_iterator it(folder, ec);
  if (ec) throw InputError("cannot read scan folder '" + name + "': " + ec.message());
  for (const fs::directory_entry& e : it) {
    const std::string fname = e.path().filename().string();
    if (fname.empty() || fname.front() == '.') continue;
    std::error_code fec;
    if (!e.is_regular_file(fec)) continue;
    if (isScanExtension(e.path()))
      scans.push_back(e.path());
    else
      ++others;
  }
  if (scans.empty())
    throw InputError("scan folder '" + name + "' has no point cloud files (.ply, .pcd, .bin)");
  std::sort(scans.begin(), scans.end(), [](const fs::path& a, const fs::path& b) {
    return a.filename().string() < b.filename().string();
  });
  if (other_files != nullptr) *other_files = others;
  return scans;
}

ScanSet matchScans(const fs::path& folder, const std::vector<StampedPose>& trajectory,
                   const std::string& trajectory_name, const ScanMatchOptions& options) {
  ScanSet set;
  const std::vector<fs::path> files = listScanFiles(folder, &set.other_files);
  if (files.size() > trajectory.size())
    throw InputError("scan folder '" + folder.string() + "' has " + std::to_string(files.size()) +
                     " scans, more than the " + std::to_string(trajectory.size()) +
                     " poses of trajectory '" + trajectory_name + "'");
  std::vector<MatchedScan> scans;
  bool all_timed = true;
  for (const fs::path& f : files) {
    scans.push_back(MatchedScan{f, 0, timestampInName(f)});
    all_timed = all_timed && scans.back().name_time.has_value();
  }
  const bool by_time = options.rule == ScanMatchRule::by_timestamp ||
                       (options.rule == ScanMatchRule::automatic && all_timed);
  if (!by_time) {
    for (std::size_t i = 0; i < scans.size(); ++i) scans[i].pose_index = i;
    set.matched_by = ScanMatchRule::by_index;
    set.scans = std::move(scans);
    return set;
  }
  for (const MatchedScan& s : scans)
    if (!s.name_time)
      throw InputError("scan '" + s.file.string() +
                       "' has no timestamp in its name (expected <seconds>.<fraction> after the "
                       "last '_', e.g. scan_12_1234.567.ply)");
  std::stable_sort(scans.begin(), scans.end(), [](const MatchedScan& a, const MatchedScan& b) {
    return *a.name_time < *b.name_time;
  });
  std::vector<std::size_t> owner(trajectory.size(), SIZE_MAX);
  for (std::size_t i = 0; i < scans.size(); ++i) {
    MatchedScan& s = scans[i];
    const double t = *s.name_time;
    // The nearest pose: the first at or after t, or the one before it.
    const auto it = std::lower_bound(trajectory.begin(), trajectory.end(), t,
                                     [](const StampedPose& p, double x) { return p.time < x; });
    std::size_t k = static_cast<std::size_t>(it - trajectory.begin());
    if (k == trajectory.size() || (k > 0 && t - trajectory[k - 1].time <= trajectory[k].time - t))
      --k;
    const double dt = std::abs(trajectory[k].time - t);
    if (!(dt <= options.max_time_difference))
      throw InputError("scan '" + s.file.string() + "' (t = " + numberText(t) +
                       ") has no pose within " + numberText(options.max_time_difference) +
                       " s in trajectory '" + trajectory_name + "' (nearest: pose " +
                       std::to_string(k) + ", t = " + numberText(trajectory[k].time) + ")");
    if (owner[k] != SIZE_MAX)
      throw InputError("scans '" + scans[owner[k]].file.string() + "' and '" + s.file.string() +
                       "' both match pose " + std::to_string(k) +
                       " (t = " + numberText(trajectory[k].time) + ") of trajectory '" +
                       trajectory_name + "'");
    owner[k] = i;
    s.pose_index = k;
  }
  set.matched_by = ScanMatchRule::by_timestamp;
  set.scans = std::move(scans);
  return set;
}

}  // namespace voxprm
