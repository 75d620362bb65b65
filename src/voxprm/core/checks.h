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
/// Grid cells along the longest axis of a map voxelize builds (1..4096): no grid with more cells
/// along an axis has exact float32 distances ((4096 - 1)^2 is the largest square below 2^24,
/// voxel/grid.h's kMaxSquaredVoxelDistance); the grid's own check refuses the grids within the
/// range that are still too large.
inline constexpr IntRange kVoxelizeResolutionRange{1, 4096};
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
/// A time limit: requirePositiveSeconds's message for NaN, 0 and negative values, but +inf is
/// accepted, as is any value too large for the clock: both mean no limit (Deadline saturates).
/// @throws InputError "<name>: must be a positive number of seconds, got <v>"
void requireTimeLimit(std::string_view name, double seconds);

/// Threads a user may ask for, per hardware thread. Threads beyond the cores only take turns on
/// them, and results never depend on the count; a few per core still serve (testing that, or a
/// machine whose cores are busy elsewhere), but each thread costs a stack and per-thread buffers,
/// and a typo such as 1000000000 would try to start a billion threads and never return.
inline constexpr std::int64_t kThreadsPerHardwareThread = 8;
/// std::thread::hardware_concurrency(), 1 when it is unknown.
[[nodiscard]] std::int64_t hardwareThreads();
/// kThreadsPerHardwareThread x hardwareThreads().
[[nodiscard]] std::int64_t maxThreads();
/// A thread count: lo (1, or 0 where 0 means all hardware threads) up to maxThreads().
/// @throws InputError "<name>: must be in <lo>..<max> (8 x the <n> hardware threads), got <v>"
void requireThreadCount(std::string_view name, std::int64_t v, std::int64_t lo = 1);

/// A seed as typed: decimal digits for a number in 0..2^64 - 1 (every seed voxprm takes is 64
/// bits wide), no sign, no spaces.
/// @throws InputError "<name>: must be a non-negative integer below 2^64, got <text>"
[[nodiscard]] std::uint64_t parseSeed(std::string_view name, std::string_view text);
/// @throws InputError "<name>: must be a finite number >= 0, got <v>"
void requireNonNegative(std::string_view name, double v);
/// @throws InputError "<name>: must be 0 or a finite number >= <lo>, got <v>"
void requireZeroOrAtLeast(std::string_view name, double v, double lo);
/// @throws InputError "<name>: must be in [<lo>, <hi>], got <v>" (NaN refused)
void requireInInterval(std::string_view name, double v, double lo, double hi);
/// @throws InputError "<name>: must be in (<lo>, <hi>], got <v>" (NaN refused)
void requireInHalfOpenInterval(std::string_view name, double v, double lo, double hi);

}  // namespace voxprm
