#pragma once
// Runs the voxprm binary (VOXPRM_CLI_PATH) from the CLI tests: exit status, stdout, stderr;
// runVoxprmWith also under resource limits or as another user (tests/cli/disk_test.cpp).
#include <fcntl.h>
#include <grp.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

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

/// What runVoxprmWith's child sets between fork and exec.
struct ChildSetup {
  /// RLIMIT_FSIZE in bytes (`ulimit -f`), with SIGXFSZ ignored, so that a write past it fails
  /// with EFBIG instead of killing the process.
  std::optional<rlim_t> file_size_limit{};
  std::optional<rlim_t> address_space_limit{};  ///< RLIMIT_AS in bytes (`ulimit -v`)
  std::optional<rlim_t> data_limit{};           ///< RLIMIT_DATA in bytes (`ulimit -d`)
  /// Run as this user and group (setgroups, setgid, setuid: needs root), e.g. 65534, nobody.
  std::optional<uid_t> user{};
  std::optional<gid_t> group{};
};

/// The status runVoxprmWith reports when the child could not be set up or the binary not run
/// (its reason on stderr, "runVoxprmWith: ...").
inline constexpr int kChildSetupFailed = 125;

/// Runs `voxprm <args>` (each an argument as it is, no shell) in `cwd` (the scratch folder when
/// empty) with `setup` applied to the child. A run that hangs is killed after 300 s (SIGALRM;
/// status -1).
inline CliRun runVoxprmWith(const std::vector<std::string>& args, const ChildSetup& setup,
                            const std::filesystem::path& cwd = {}) {
  // Everything the child needs is made before the fork: after it, only async-signal-safe calls.
  const std::string dir = (cwd.empty() ? scratchDir() : cwd).string();
  std::vector<std::string> argv_s{VOXPRM_CLI_PATH};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  CliRun r;
  int out[2], err[2];
  if (::pipe2(out, O_CLOEXEC) != 0) return r;
  if (::pipe2(err, O_CLOEXEC) != 0) {
    ::close(out[0]);
    ::close(out[1]);
    return r;
  }
  const pid_t child = ::fork();
  if (child == 0) {
    auto fail = [&](const char* what) {
      const char head[] = "runVoxprmWith: ";
      (void)!::write(2, head, sizeof head - 1);
      (void)!::write(2, what, __builtin_strlen(what));
      (void)!::write(2, "\n", 1);
      ::_exit(kChildSetupFailed);
    };
    if (::dup2(out[1], 1) < 0 || ::dup2(err[1], 2) < 0) ::_exit(kChildSetupFailed);
    if (::chdir(dir.c_str()) != 0) fail("chdir");
    auto limit = [&](int resource, const std::optional<rlim_t>& v, const char* what) {
      if (!v) return;
      const rlimit rl{*v, *v};
      if (::setrlimit(resource, &rl) != 0) fail(what);
    };
    if (setup.file_size_limit) ::signal(SIGXFSZ, SIG_IGN);
    limit(RLIMIT_FSIZE, setup.file_size_limit, "setrlimit RLIMIT_FSIZE");
    limit(RLIMIT_AS, setup.address_space_limit, "setrlimit RLIMIT_AS");
    limit(RLIMIT_DATA, setup.data_limit, "setrlimit RLIMIT_DATA");
    if (setup.group && (::setgroups(0, nullptr) != 0 || ::setgid(*setup.group) != 0))
      fail("setgid");
    if (setup.user && ::setuid(*setup.user) != 0) fail("setuid");
    ::alarm(300);  // survives exec: a hang ends the run
    ::execv(argv[0], argv.data());
    fail("exec (is the binary reachable for this user?)");
  }
  ::close(out[1]);
  ::close(err[1]);
  if (child < 0) {
    ::close(out[0]);
    ::close(err[0]);
    return r;
  }
  // Both pipes at once: a child filling one while this reads the other would block.
  std::array<pollfd, 2> fds{{{out[0], POLLIN, 0}, {err[0], POLLIN, 0}}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open = 2;
  while (open > 0) {
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      std::array<char, 4096> buf{};
      const ssize_t n = ::read(fds[i].fd, buf.data(), buf.size());
      if (n > 0) {
        sinks[i]->append(buf.data(), static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open;
      }
    }
  }
  for (const pollfd& f : fds)
    if (f.fd >= 0) ::close(f.fd);
  int st = 0;
  while (::waitpid(child, &st, 0) < 0 && errno == EINTR) {
  }
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace voxprm::testing
