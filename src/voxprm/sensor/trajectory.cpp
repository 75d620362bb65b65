#include "voxprm/sensor/trajectory.h"

#include <cmath>
#include <limits>

#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/sensor/text_scan.h"

namespace voxprm {
namespace {

using sensor_detail::LineReader;
using sensor_detail::numberText;
using sensor_detail::parseDouble;
using sensor_detail::splitWords;
using sensor_detail::trimmed;

// Unit length to rounding: |q|^2 within a few units in the last place of 1.
bool unitToRounding(const Quat& q) {
  return std::abs(q.squaredNorm() - 1.0) <= 8 * std::numeric_limits<double>::epsilon();
}

}  // namespace

std::vector<StampedPose> parseTrajectory(std::string_view text, const std::string& name) {
  if (const auto nul = text.find('\0'); nul != std::string_view::npos)
    throw InputError(name + ": not a text trajectory file (binary data at byte " +
                     std::to_string(nul) + ")");
  std::vector<StampedPose> out;
  LineReader lines(text);
  std::string_view line;
  std::vector<std::string_view> w;
  std::uint64_t previous_line = 0;
  while (lines.next(line)) {
    const std::string where = name + ":" + std::to_string(lines.lineNo()) + ": ";
    const std::string_view content = trimmed(line.substr(0, line.find('#')));
    if (content.empty()) continue;
    splitWords(content, w);
    if (w.size() != 8)
      throw InputError(where + "expected 8 numbers 'timestamp tx ty tz qx qy qz qw', got " +
                       std::to_string(w.size()) + ": '" + std::string(content) + "'");
    double v[8];
    for (int i = 0; i < 8; ++i) {
      if (!parseDouble(w[i], v[i]))
        throw InputError(where + "non-numeric value '" + std::string(w[i]) + "'");
      if (!std::isfinite(v[i]))
        throw InputError(where + "non-finite value '" + std::string(w[i]) + "'");
    }
    if (!out.empty() && !(v[0] > out.back().time))
      throw InputError(where + "timestamp " + std::string(w[0]) +
                       " is not after the previous one, " + numberText(out.back().time) +
                       " (line " + std::to_string(previous_line) + ")");
    Quat q(v[7], v[4], v[5], v[6]);
    if (q.coeffs().isZero(0.0))
      throw InputError(where + "zero quaternion (qx qy qz qw = " + std::string(w[4]) + " " +
                       std::string(w[5]) + " " + std::string(w[6]) + " " + std::string(w[7]) + ")");
    if (!unitToRounding(q)) {
      // Scaled by the largest component first, so that neither tiny nor huge values under- or
      // overflow the norm.
      q.coeffs() /= q.coeffs().cwiseAbs().maxCoeff();
      q.normalize();
    }
    out.push_back(StampedPose{v[0], Pose{Vec3(v[1], v[2], v[3]), q}});
    previous_line = lines.lineNo();
  }
  if (out.empty()) throw InputError("trajectory file '" + name + "' has no poses");
  return out;
}

std::vector<StampedPose> readTrajectory(const std::filesystem::path& file) {
  return parseTrajectory(readFile(file, "trajectory file"), file.string());
}

std::string formatTrajectory(const std::vector<StampedPose>& poses) {
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const StampedPose& s = poses[i];
    VOXPRM_DEMAND(std::isfinite(s.time) && (i == 0 || s.time > poses[i - 1].time),
                  "trajectory times must be finite and increase");
    VOXPRM_DEMAND(s.pose.p.allFinite() && s.pose.q.coeffs().allFinite() && unitToRounding(s.pose.q),
                  "trajectory poses must be finite with unit quaternions");
    const double v[8] = {s.time,       s.pose.p.x(), s.pose.p.y(), s.pose.p.z(),
                         s.pose.q.x(), s.pose.q.y(), s.pose.q.z(), s.pose.q.w()};
    for (int k = 0; k < 8; ++k) {
      out += numberText(v[k]);
      out += k < 7 ? ' ' : '\n';
    }
  }
  return out;
}

void writeTrajectory(const std::filesystem::path& file, const std::vector<StampedPose>& poses) {
  writeFileAtomic(file, formatTrajectory(poses));
}

}  // namespace voxprm
