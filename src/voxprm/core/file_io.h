#pragma once
#include <filesystem>
#include <string>

namespace voxprm {

/// Reads a whole file. @throws InputError "cannot read <what> '<file>': <reason>" when it is
/// missing, a directory, not a regular file (a FIFO or device would block) or unreadable.
[[nodiscard]] std::string readFile(const std::filesystem::path& file, const std::string& what);

/// Writes `contents` to `file` through a temporary file in the same folder, flushed, then
/// renamed over the target, so a reader never sees a partial file and a killed writer leaves
/// the old file intact. @throws InputError when the file cannot be written.
void writeFileAtomic(const std::filesystem::path& file, const std::string& contents);

}  // namespace voxprm
