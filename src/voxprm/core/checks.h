#pragma once
// Range checks on user-given numbers, one message form for each kind of range, so that the
// CLI, the Python module and the library refuse the same value with the same words. Each throws
// InputError with one line "<name>: must be ..., got <value>", <name> being what the user typed
// (an option such as "--threads", a keyword such as "threads", a setting such as
// "voxel sampler setting 'band'").
#include <cstdint>
#include <string_view>

namespace voxprm {

/// A closed range of whole numbers.
struct IntRange {
  std::int64_t lo, hi;
  [[nodiscard]] constexpr bool contains(std::int64_t v) const { return v >= lo && v <= hi; }
};

/// Grid cells along the longest axis of a voxel map (2..2048).
inline constexpr IntRange kResolutionRange{2, 2048};
/// The medial axis' relaxation factor k (0..26: a voxel has 26 neighbours).
inline constexpr IntRange kRelaxationRange{0, 26};

/// @throws InputError "<name>: must be in <lo>..<hi>, got <v>"
void requireInRange(std::string_view name, std::int64_t v, IntRange range);
/// requireInRange for a number that must also be whole (a setting parsed as a double): the same
/// message for 2.5 as for 30. @throws InputError "<name>: must be in <lo>..<hi>, got <v>"
void requireWholeInRange(std::string_view name, double v, IntRange range);
/// @throws InputError "<name>: must be at least <lo>, got <v>"
void requireAtLeast(std::string_view name, std::int64_t v, std::int64_t lo);
/// @throws InputError "<name>: must be a positive number of seconds, got <v>" (NaN, +-inf, 0
///         and negative values are refused)
void requirePositiveSeconds(std::string_view name, double v);
/// @throws InputError "<name>: must be a finite number >= 0, got <v>"
void requireNonNegative(std::string_view name, double v);
/// @throws InputError "<name>: must be in [<lo>, <hi>], got <v>" (NaN refused)
void requireInInterval(std::string_view name, double v, double lo, double hi);
/// @throws InputError "<name>: must be in (<lo>, <hi>], got <v>" (NaN refused)
void requireInHalfOpenInterval(std::string_view name, double v, double lo, double hi);

}  // namespace voxprm
