#include "voxprm/core/checks.h"

#include <cmath>
#include <sstream>
#include <string>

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

void requireNonNegative(std::string_view name, double v) {
  if (!(v >= 0.0 && std::isfinite(v))) refuse(name, "a finite number >= 0, got ", v);
}

void requireInInterval(std::string_view name, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) refuse(name, "in [", lo, ", ", hi, "], got ", v);
}

void requireInHalfOpenInterval(std::string_view name, double v, double lo, double hi) {
  if (!(v > lo && v <= hi)) refuse(name, "in (", lo, ", ", hi, "], got ", v);
}

}  // namespace voxprm
