#pragma once
// Output locations checked before any work, so that a run which could not write its results
// fails at once and writes nothing (each file itself is written atomically, core/file_io.h);
// the writes themselves report a failure (a full disk, a file-size limit) under the option that
// named the file.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"

namespace voxprm::cli {

/// The reason a new entry cannot be made in `dir` (strerror: "Permission denied", "Read-only
/// file system"), or empty when it can.
inline std::string cannotWriteIn(const std::filesystem::path& dir) {
  if (::access(dir.c_str(), W_OK | X_OK) == 0) return {};
  return std::strerror(errno);
}

/// @throws InputError "<option>: cannot write '<file>': ..." when `file` is a folder, its
///         folder does not exist or this process may not write in it. An empty `file` (option
///         not given) passes.
inline void requireOutputFile(std::string_view option, const std::filesystem::path& file) {
  if (file.empty()) return;
  const std::string head = std::string(option) + ": cannot write '" + file.string() + "': ";
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw InputError(head + "it is a directory");
  const std::filesystem::path dir = file.parent_path().empty() ? "." : file.parent_path();
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(head + "folder '" + dir.string() + "' does not exist");
  // A device or FIFO (/dev/null) is written in place: it must be writable, not its folder.
  const auto st = std::filesystem::status(file, ec);
  if (std::filesystem::is_character_file(st) || std::filesystem::is_fifo(st)) {
    if (::access(file.c_str(), W_OK) != 0) throw InputError(head + std::strerror(errno));
    return;
  }
  if (const std::string why = cannotWriteIn(dir); !why.empty()) throw InputError(head + why);
}

/// @throws InputError "<option>: cannot create folder '<dir>': ..." when `dir` or the nearest
///         of its ancestors that exists is not a folder, or this process may not write in it
///         ("<option>: cannot write in folder '<dir>': <reason>" when `dir` exists). An empty
///         `dir` passes.
inline void requireOutputFolder(std::string_view option, const std::filesystem::path& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  for (std::filesystem::path p = dir; !p.empty(); p = p.parent_path()) {
    if (!std::filesystem::exists(p, ec)) {
      if (p == p.parent_path()) break;
      continue;
    }
    if (!std::filesystem::is_directory(p, ec))
      throw InputError(std::string(option) + ": cannot create folder '" + dir.string() + "': '" +
                       p.string() + "' is a file");
    if (const std::string why = cannotWriteIn(p); !why.empty())
      throw InputError(std::string(option) +
                       (p == dir ? ": cannot write in folder '" : ": cannot create folder '") +
                       dir.string() + "': " + why);
    return;
  }
  // No ancestor exists: a relative path, created in the working folder.
  if (dir.is_relative())
    if (const std::string why = cannotWriteIn("."); !why.empty())
      throw InputError(std::string(option) + ": cannot create folder '" + dir.string() +
                       "': " + why);
}

/// Runs `write()`, the writing of the output that `option` names: a file or folder it cannot
/// write (OutputError "cannot write '<file>': <reason>") comes out as the InputError
/// "<option>: cannot write '<file>': <reason>".
template <class Write>
decltype(auto) writeOutput(std::string_view option, Write&& write) {
  try {
    return std::forward<Write>(write)();
  } catch (const OutputError& e) {
    throw InputError(std::string(option) + ": " + e.what());
  }
}

/// The folder of a command's outputs, created now (with its missing parents) and, when the
/// command fails (an exception leaves the scope), removed again with the parents it created
/// if nothing was written into them: a failed run leaves no empty folder behind.
class OutputFolder {
 public:
  /// @throws InputError "<option>: cannot create folder '<dir>': <reason>".
  OutputFolder(std::string_view option, std::filesystem::path dir)
      : dir_(std::move(dir)),
        created_(writeOutput(option, [&] { return createFolder(dir_); })),
        exceptions_(std::uncaught_exceptions()) {}
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  ~OutputFolder() {
    if (created_.empty() || std::uncaught_exceptions() <= exceptions_) return;
    for (std::filesystem::path p = dir_;; p = p.parent_path()) {
      std::error_code ec;
      if (!std::filesystem::remove(p, ec)) return;  // not empty (or gone): keep the rest
      if (p == created_ || p == p.parent_path()) return;
    }
  }
  [[nodiscard]] const std::filesystem::path& path() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::filesystem::path created_;  // the outermost folder made here; empty: it existed
  int exceptions_;
};

}  // namespace voxprm::cli
