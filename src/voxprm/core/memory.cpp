#include "voxprm/core/memory.h"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "voxprm/core/error.h"

namespace voxprm {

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

std::optional<AddressSpaceLimit> addressSpaceLimit() {
  std::optional<AddressSpaceLimit> tightest;
  auto consider = [&](int resource, const char* field, const char* name, const char* ulimit) {
    rlimit rl{};
    if (::getrlimit(resource, &rl) != 0 || rl.rlim_cur == RLIM_INFINITY) return;
    const std::uint64_t limit = rl.rlim_cur;
    const std::uint64_t used = statusField(field);
    const AddressSpaceLimit l{limit, used < limit ? limit - used : 0, name, ulimit};
    if (!tightest || l.left_bytes < tightest->left_bytes) tightest = l;
  };
  consider(RLIMIT_AS, "VmSize:", "address space", "ulimit -v");
  consider(RLIMIT_DATA, "VmData:", "data segment", "ulimit -d");
  return tightest;
}

std::uint64_t memoryBudgetBytes(std::uint64_t limit_bytes) {
  const auto as = addressSpaceLimit();
  return as ? std::min(limit_bytes, as->left_bytes) : limit_bytes;
}

namespace {
std::string needs(std::uint64_t bytes, const std::string& what, const std::string& detail) {
  std::string msg = what + " needs " + formatBytes(bytes);
  if (!detail.empty()) msg += " (" + detail + ")";
  return msg;
}

[[noreturn]] void outOfAddressSpace(const AddressSpaceLimit& as, std::uint64_t bytes,
                                    const std::string& what, const std::string& detail) {
  throw InputError(needs(bytes, what, detail) + ", more than the " + as.name +
                   " left under the limit of " + formatBytes(as.limit_bytes) + " (" + as.ulimit +
                   ")");
}
}  // namespace

void requireMemory(std::uint64_t bytes, std::uint64_t limit_bytes, const std::string& what,
                   const std::string& detail) {
  if (bytes > limit_bytes)
    throw InputError(needs(bytes, what, detail) + ", more than the memory limit of " +
                     formatBytes(limit_bytes));
  if (const auto as = addressSpaceLimit(); as && bytes > as->left_bytes)
    outOfAddressSpace(*as, bytes, what, detail);
}

void rethrowAllocationFailure(std::uint64_t bytes, const std::string& what,
                              const std::string& detail) {
  if (const auto as = addressSpaceLimit()) outOfAddressSpace(*as, bytes, what, detail);
  throw;
}

std::uint64_t peakRssBytes() { return statusField("VmHWM:"); }
std::uint64_t currentRssBytes() { return statusField("VmRSS:"); }

}  // namespace voxprm
