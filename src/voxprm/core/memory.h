#pragma once
// Memory budget: every large allocation is estimated first and refused with a message when it
// would not fit, in the configured limit or in what a system limit on the address space
// (ulimit -v, ulimit -d) leaves, instead of letting the process fail or be killed half-way.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace voxprm {

/// Default limit for one data structure: 8 GiB (a third of this project's 24 GiB machines).
inline constexpr std::uint64_t kDefaultMemoryLimitBytes = 8ULL << 30;

/// "1.50 GiB", "12.0 MiB", "512 B".
std::string formatBytes(std::uint64_t bytes);

/// A limit the system puts on this process's memory (setrlimit), and how much of it is left.
struct AddressSpaceLimit {
  std::uint64_t limit_bytes{0};
  std::uint64_t left_bytes{0};  ///< the limit less what the process already has
  const char* name{""};         ///< "address space" (RLIMIT_AS) or "data segment" (RLIMIT_DATA)
  const char* ulimit{""};       ///< the shell's name for it: "ulimit -v" or "ulimit -d"
};

/// The tighter of RLIMIT_AS less the mapped size (VmSize) and RLIMIT_DATA less the data segment
/// (VmData), or nullopt when neither limit is set.
std::optional<AddressSpaceLimit> addressSpaceLimit();

/// What one data structure may take now: limit_bytes, or less when an address-space limit
/// leaves less.
std::uint64_t memoryBudgetBytes(std::uint64_t limit_bytes);

/// Checks an allocation before it is made. Throws InputError
/// "<what> needs <bytes> (<detail>), more than the memory limit of <limit>" when
/// bytes > limit_bytes, and "<what> needs <bytes> (<detail>), more than the address space left
/// under the limit of <limit> (ulimit -v)" (or "the data segment ... (ulimit -d)") when it would
/// not fit in what this process's RLIMIT_AS or RLIMIT_DATA leaves.
void requireMemory(std::uint64_t bytes, std::uint64_t limit_bytes, const std::string& what,
                   const std::string& detail = {});

/// For an allocation that requireMemory let through and that failed all the same (the estimate
/// leaves out scratch buffers, thread stacks and malloc arenas): called in a
/// `catch (const std::bad_alloc&)`, throws requireMemory's address-space message (the
/// allocation did not fit in what was left) when such a limit is set, else rethrows.
[[noreturn]] void rethrowAllocationFailure(std::uint64_t bytes, const std::string& what,
                                           const std::string& detail = {});

/// Peak resident set size of this process so far (VmHWM), in bytes; 0 when unknown.
std::uint64_t peakRssBytes();
/// Current resident set size (VmRSS), in bytes; 0 when unknown.
std::uint64_t currentRssBytes();

}  // namespace voxprm
