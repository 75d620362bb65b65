#include "voxprm/problem/queries_file.h"

#include <cmath>
#include <sstream>

#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"

namespace voxprm {

Pose poseFromNumbers(std::span<const double, 7> v, const std::string& where) {
  for (const double x : v)
    if (!std::isfinite(x)) {
      std::ostringstream m;
      m << where << ": must be 7 finite numbers (x y z qx qy qz qw), got " << x;
      throw InputError(m.str());
    }
  const Quat q(v[6], v[3], v[4], v[5]);
  const double norm = q.norm();
  if (!(std::abs(norm - 1.0) <= kQuaternionUnitTolerance)) {
    std::ostringstream m;
    m << where << ": quaternion (qx qy qz qw) must have unit length, got norm " << norm;
    throw InputError(m.str());
  }
  return Pose{Vec3(v[0], v[1], v[2]), q.normalized()};
}

std::vector<PoseQuery> readQueries(const std::filesystem::path& file) {
  const std::string name = file.string();
  const std::string text = readFile(file, "queries file");
  std::vector<PoseQuery> out;
  std::istringstream in(text);
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream fields(line);
    std::vector<double> v;
    std::string token;
    const std::string where = name + ":" + std::to_string(n);
    while (fields >> token) {
      double x = 0;
      std::size_t used = 0;
      try {
        x = std::stod(token, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != token.size()) throw InputError(where + ": '" + token + "' is not a number");
      v.push_back(x);
    }
    if (v.empty()) continue;
    if (v.size() != 14)
      throw InputError(where +
                       ": expected 14 numbers (start x y z qx qy qz qw, goal x y z qx "
                       "qy qz qw), got " +
                       std::to_string(v.size()));
    const std::span<const double, 14> all(v.data(), 14);
    out.push_back({poseFromNumbers(all.first<7>(), where + " start"),
                   poseFromNumbers(all.last<7>(), where + " goal"), n});
  }
  if (out.empty())
    throw InputError(name + ": no queries (one start/goal pair of 14 numbers a line)");
  return out;
}

}  // namespace voxprm
