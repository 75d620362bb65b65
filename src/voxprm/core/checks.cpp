#include "voxprm/core/checks.h"

#include <charconv>
#include <cmath>
#include <sstream>
#include <string>
#include <thread>

#include "voxprm/core/error.h"

namespace voxprm {
namespace {

template <class... Parts>
[[noreturn]] void refuse(std::string_view name, const Parts&... parts) {
  std::ostringstream m;
  m << name << ": must be ";
  (m << ... << parts);
  throw InputError(m.str());
}

}  // namespace

void requireInRange(std::string_view name, std::int64_t v, IntRange range) {
  if (!range.contains(v)) refuse(name, "in ", range.lo, "..", range.hi, ", got ", v);
}

void requireWholeInRange(std::string_view name, double v, IntRange range) {
  // Compared as doubles: no value is converted, so none can overflow.
  if (!(v >= static_cast<double>(range.lo) && v <= static_cast<double>(range.hi)) ||
      v != std::floor(v))
    refuse(name, "in ", range.lo, "..", range.hi, ", got ", v);
}

void requireAtLeast(std::string_view name, std::int64_t v, std::int64_t lo) {
  if (v < lo) refuse(name, "at least ", lo, ", got ", v);
}

void requirePositiveSeconds(std::string_view name, double v) {
  if (!(v > 0.0 && std::isfinite(v))) refuse(name, "a positive number of seconds, got ", v);
}

void requireTimeLimit(std::string_view name, double seconds) {
  if (!(seconds > 0.0)) refuse(name, "a positive number of seconds, got ", seconds);
}

std::int64_t hardwareThreads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<std::int64_t>(n);
}

std::int64_t maxThreads() { return kThreadsPerHardwareThread * hardwareThreads(); }

void requireThreadCount(std::string_view name, std::int64_t v, std::int64_t lo) {
  const std::int64_t hw = hardwareThreads();
  if (v < lo || v > maxThreads())
    refuse(name, "in ", lo, "..", maxThreads(), " (", kThreadsPerHardwareThread, " x the ", hw,
           hw == 1 ? " hardware thread" : " hardware threads", "), got ", v);
}

std::uint64_t parseSeed(std::string_view name, std::string_view text) {
  std::uint64_t v = 0;
  const char* end = text.data() + text.size();
  // from_chars takes no sign and no spaces, and reports a value past 2^64 - 1.
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end)
    refuse(name, "a non-negative integer below 2^64, got ", text);
  return v;
}

void requireNonNegative(std::string_view name, double v) {
  if (!(v >= 0.0 && std::isfinite(v))) refuse(name, "a finite number >= 0, got ", v);
}

void requireZeroOrAtLeast(std::string_view name, double v, double lo) {
  if (!(v == 0.0 || (v >= lo && std::isfinite(v))))
    refuse(name, "0 or a finite number >= ", lo, ", got ", v);
}

void requireInInterval(std::string_view name, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) refuse(name, "in [", lo, ", ", hi, "], got ", v);
}

void requireInHalfOpenInterval(std::string_view name, double v, double lo, double hi) {
  if (!(v > lo && v <= hi)) refuse(name, "in (", lo, ", ", hi, "], got ", v);
}

}  // namespace voxprm
