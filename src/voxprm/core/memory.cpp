#include "voxprm/core/memory.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "voxprm/core/error.h"

namespace voxprm {

std::string formatBytes(std::uint64_t bytes) {
  static constexpr const char* kUnits[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1024.0 && u < 6) {
    v /= 1024.0;
    ++u;
  }
  char buf[32];
  if (u == 0)
    std::snprintf(buf, sizeof buf, "%llu B", static_cast<unsigned long long>(bytes));
  else
    std::snprintf(buf, sizeof buf, v < 10 ? "%.2f %s" : "%.1f %s", v, kUnits[u]);
  return buf;
}

void requireMemory(std::uint64_t bytes, std::uint64_t limit_bytes, const std::string& what,
                   const std::string& detail) {
  if (bytes <= limit_bytes) return;
  std::string msg = what + " needs " + formatBytes(bytes);
  if (!detail.empty()) msg += " (" + detail + ")";
  msg += ", more than the memory limit of " + formatBytes(limit_bytes);
  throw InputError(msg);
}

namespace {
std::uint64_t statusField(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string k(key);
  while (std::getline(in, line)) {
    if (line.compare(0, k.size(), k) == 0) {
      std::istringstream s(line.substr(k.size()));
      std::uint64_t kb = 0;
      s >> kb;
      return kb * 1024;
    }
  }
  return 0;
}
}  // namespace

std::uint64_t peakRssBytes() { return statusField("VmHWM:"); }
std::uint64_t currentRssBytes() { return statusField("VmRSS:"); }

}  // namespace voxprm
