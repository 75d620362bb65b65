#pragma once
// Memory budget: every large allocation is estimated first and refused with a message when it
// would not fit, instead of letting the process be killed half-way.
#include <cstddef>
#include <cstdint>
#include <string>

namespace voxprm {

/// Default limit for one data structure: 8 GiB (a third of this project's 24 GiB machines).
inline constexpr std::uint64_t kDefaultMemoryLimitBytes = 8ULL << 30;

/// "1.50 GiB", "12.0 MiB", "512 B".
std::string formatBytes(std::uint64_t bytes);

/// Throws InputError "<what> needs <bytes> (<detail>), more than the memory limit of <limit>"
/// when bytes > limit_bytes.
void requireMemory(std::uint64_t bytes, std::uint64_t limit_bytes, const std::string& what,
                   const std::string& detail = {});

/// Peak resident set size of this process so far (VmHWM), in bytes; 0 when unknown.
std::uint64_t peakRssBytes();
/// Current resident set size (VmRSS), in bytes; 0 when unknown.
std::uint64_t currentRssBytes();

}  // namespace voxprm
