#pragma once
// Runs the voxprm binary (VOXPRM_CLI_PATH) from the CLI tests: exit status, stdout, stderr.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

namespace voxprm::testing {

struct CliRun {
  int status{-1};
  std::string out;
  std::string err;
};

/// A scratch folder for this test process, removed at exit.
inline std::filesystem::path scratchDir() {
  struct Dir {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("voxprm_cli_test_" + std::to_string(::getpid()));
    Dir() { std::filesystem::create_directories(path); }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

/// How much longer than normal a planning time limit must be on this build: the value of
/// VOXPRM_TEST_TIME_SCALE (scripts/sanitize.sh sets it, since ASan at -O1 runs the voxel map and
/// the checks several times slower), else 1. Only limits a test needs to be long enough scale;
/// nothing asserts a duration.
inline double timeScale() {
  const char* s = std::getenv("VOXPRM_TEST_TIME_SCALE");
  if (s == nullptr) return 1.0;
  const double v = std::atof(s);
  return v >= 1.0 ? v : 1.0;
}

/// `seconds` times timeScale(), as a command-line number.
inline std::string scaledSeconds(double seconds) {
  std::ostringstream o;
  o << seconds * timeScale();
  return o.str();
}

/// Shell-quoted. (Built by appending: GCC 12's -Wrestrict misfires on "'" + s + "'".)
inline std::string quoted(const std::filesystem::path& p) {
  std::string s(1, '\'');
  s.append(p.string());
  s.push_back('\'');
  return s;
}

/// Runs `voxprm <args>` (args are passed to the shell as they are) in `cwd` (the scratch folder
/// when empty). A run that hangs is killed after 300 s (coreutils' timeout; status 124), so
/// a hang fails the test instead of stalling the suite.
inline CliRun runVoxprm(const std::string& args, const std::filesystem::path& cwd = {}) {
  const auto err_file = scratchDir() / "stderr.txt";
  std::string cmd = "cd ";
  cmd.append(quoted(cwd.empty() ? scratchDir() : cwd)).append(" && ");
  cmd.append("timeout -k 10 300 ")
      .append(quoted(VOXPRM_CLI_PATH))
      .append(" ")
      .append(args)
      .append(" 2>")
      .append(quoted(err_file));
  CliRun r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int st = ::pclose(pipe);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream e(err_file);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  return r;
}

}  // namespace voxprm::testing
