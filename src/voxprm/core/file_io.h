#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

#include "voxprm/core/error.h"

namespace voxprm {

/// A file that could not be written or a folder that could not be created (a full disk, a
/// file-size limit, a read-only folder). Its message is "cannot write '<file>': <reason>" or
/// "cannot create folder '<dir>': <reason>", <reason> the system's (strerror); the CLI puts the
/// option that named the file in front of it.
class OutputError : public InputError {
 public:
  using InputError::InputError;
};

/// Reads a whole file. @throws InputError "cannot read <what> '<file>': <reason>" when it is
/// missing, a directory, not a regular file (a FIFO or device would block) or unreadable.
[[nodiscard]] std::string readFile(const std::filesystem::path& file, const std::string& what);

/// Writes `contents` to `file` through a temporary file in the same folder,
/// `<file>.tmp.<pid>.<n>` (unique per process and per call), flushed to the disk, then renamed
/// over the target: a reader never sees a partial file, a killed writer leaves the old file
/// intact, and of two writers at once the last rename wins with a whole file. Every failure
/// (open, write, fsync, close, rename) removes the temporary file, and so does a signal's
/// clean-up (removePartialOutputBeforeExit) while it is open. A device or FIFO that exists
/// (/dev/null) is written in place instead: a rename would replace it.
/// @throws OutputError "cannot write '<file>': <reason>".
void writeFileAtomic(const std::filesystem::path& file, const std::string& contents);

/// A file written a piece at a time, each piece whole on the disk before the next: a table
/// whose rows are appended as they are made (a killed writer leaves every finished row). Each
/// append is one write under the lock of removePartialOutputBeforeExit, so a signal's clean-up
/// ends the process before or after a piece, never within it; a failed write (a full disk, a
/// file-size limit) is cut back to the file's length before it.
class AppendFile {
 public:
  /// Opens `file`, creating it when missing, and cuts it to its first `keep_bytes` bytes (0: an
  /// empty file). @throws OutputError "cannot write '<file>': <reason>".
  AppendFile(const std::filesystem::path& file, std::uintmax_t keep_bytes);
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  /// Adds `text` at the end. @throws OutputError "cannot write '<file>': <reason>", the file
  /// then as it was before the call.
  void append(const std::string& text);

  /// The file's length: what the appends so far have made of it.
  [[nodiscard]] std::uintmax_t size() const { return size_; }

 private:
  std::string name_;
  int fd_{-1};
  std::uintmax_t size_{0};
};

/// Creates `dir` and its missing parents, and remembers the folders it made so that a run
/// stopped by a signal can take them away again while they are still empty. Returns the
/// outermost folder it created (empty when `dir` already existed), for a caller that removes
/// what a failed run made. @throws OutputError "cannot create folder '<dir>': <reason>".
std::filesystem::path createFolder(const std::filesystem::path& dir);

/// For a process that a signal is ending: removes every temporary file writeFileAtomic has open,
/// then every folder createFolder made that is empty (deepest first), and keeps the registry
/// locked, so that no new temporary file can appear before the caller ends the process (with
/// _exit). Finished outputs are whole and stay: writeFileAtomic renames only complete files.
/// Never returns the lock: call it once, right before _exit, from a thread that holds no other
/// lock a writer may wait on.
void removePartialOutputBeforeExit() noexcept;

}  // namespace voxprm
