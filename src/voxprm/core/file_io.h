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

/// Creates `dir` and its missing parents (like std::filesystem::create_directories) and
/// remembers the folders this process made, so that a run stopped by a signal can take them
/// away again while they are still empty. @throws InputError "cannot create output folder
/// '<dir>': <reason>".
void createOutputFolder(const std::filesystem::path& dir);

/// For a process that a signal is ending: removes every temporary file writeFileAtomic has open,
/// then every folder createOutputFolder made that is empty (deepest first), and keeps the
/// registry locked, so that no new temporary file can appear before the caller ends the process
/// (with _exit). Finished outputs are whole and stay: writeFileAtomic renames only complete
/// files. Never returns the lock: call it once, right before _exit, from a thread that holds
/// no other lock a writer may wait on.
void removePartialOutputBeforeExit() noexcept;

}  // namespace voxprm
