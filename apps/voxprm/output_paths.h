#pragma once
// Output locations checked before any work, so that a run which could not write its results
// fails at once and writes nothing (each file itself is written atomically, core/file_io.h).
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>

#include "voxprm/core/error.h"

namespace voxprm::cli {

/// @throws InputError "<option>: cannot write '<file>': ..." when `file` is a folder or its
///         folder does not exist. An empty `file` (option not given) passes.
inline void requireOutputFile(std::string_view option, const std::filesystem::path& file) {
  if (file.empty()) return;
  const std::string head = std::string(option) + ": cannot write '" + file.string() + "': ";
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw InputError(head + "it is a directory");
  const std::filesystem::path dir = file.parent_path().empty() ? "." : file.parent_path();
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(head + "folder '" + dir.string() + "' does not exist");
}

/// @throws InputError "<option>: cannot create folder '<dir>': ..." when `dir` or the nearest
///         of its ancestors that exists is not a folder. An empty `dir` passes.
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
    return;
  }
}

}  // namespace voxprm::cli
