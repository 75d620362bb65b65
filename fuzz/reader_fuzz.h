#pragma once
// What the file-reader targets share: a private scratch folder (in /dev/shm when there is one,
// so that the writers' fsync costs nothing), the input written there as a file, and the rule for
// a refused file: the reader's InputError is one line that names the file; any other exception
// aborts, which libFuzzer reports as a crash with the input saved.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "voxprm/core/error.h"

namespace voxprm::fuzz {

inline const char* g_target = "fuzz";
inline std::filesystem::path g_dir;

[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "%s: %s\n", g_target, what.c_str());
  std::abort();
}

inline void removeScratch() {
  std::error_code ec;
  std::filesystem::remove_all(g_dir, ec);
}

/// Makes the scratch folder (removed at exit); call from LLVMFuzzerInitialize.
inline void initScratch(const char* target) {
  g_target = target;
  std::error_code ec;
  const std::filesystem::path shm = "/dev/shm";
  const std::filesystem::path base =
      std::filesystem::is_directory(shm, ec) && ::access(shm.c_str(), W_OK) == 0
          ? shm
          : std::filesystem::temp_directory_path();
  std::string tmpl = (base / ("voxprm-fuzz-" + std::string(target) + "-XXXXXX")).string();
  if (::mkdtemp(tmpl.data()) == nullptr) fail("cannot make a scratch folder in " + base.string());
  g_dir = tmpl;
  std::atexit(removeScratch);
}

/// `bytes` as the file `name` in the scratch folder; returns its path.
inline std::filesystem::path writeInput(const std::string& name, std::string_view bytes) {
  const std::filesystem::path file = g_dir / name;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out.flush()) fail("cannot write " + file.string());
  return file;
}

/// Runs read(); returns true when it returned, false when it threw an InputError, which must be
/// one line naming `file`. Anything else thrown aborts.
template <class F>
bool readsOrRefuses(const std::filesystem::path& file, F&& read) {
  try {
    read();
    return true;
  } catch (const InputError& e) {
    const std::string_view m = e.what();
    if (m.find('\n') != std::string_view::npos) fail("message is not one line: " + std::string(m));
    if (m.find(file.string()) == std::string_view::npos)
      fail("message does not name " + file.string() + ": " + std::string(m));
    return false;
  } catch (const std::exception& e) {
    fail(std::string("not an InputError: ") + e.what());
  } catch (...) {
    fail("an exception that is not a std::exception");
  }
}

}  // namespace voxprm::fuzz
