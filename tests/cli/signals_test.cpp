// Stopping a run: SIGINT and SIGTERM sent at a random moment to each long-running command end it
// with exit status 130 / 143, one stderr line, nothing on stdout, no new output file, no
// temporary file and no empty output folder left, and an output file the run would have
// replaced (roadmap build --out, query --grow's roadmap) byte for byte as it was. SIGPIPE on
// stdout ends the run quietly with its output file whole. Each command is chosen to run far
// longer than the latest moment the signal is sent, so the signal always lands mid-run (a run
// that ends first fails the test). A run that does not stop within a generous guard is killed
// and fails; how fast it stops is measured by scripts/stop_latency.py, not asserted here.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.h"

namespace voxprm {
namespace {

namespace fs = std::filesystem;
using testing::runVoxprm;
using testing::scratchDir;
const std::string kData = VOXPRM_DATA_DIR "/omplapp/";

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Starts `voxprm <args>` in `cwd` with stdout and stderr to files (or stdout to `stdout_fd`),
/// every signal unblocked and at its default action, as a shell would start it.
pid_t spawn(const std::vector<std::string>& args, const fs::path& cwd, int stdout_fd = -1) {
  std::vector<std::string> argv{VOXPRM_CLI_PATH};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  // The child: only async-signal-safe calls from here to exec.
  if (::chdir(cwd.c_str()) != 0) ::_exit(120);
  const int out =
      stdout_fd >= 0 ? stdout_fd : ::open("stdout.txt", O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int err = ::open("stderr.txt", O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (out < 0 || err < 0 || ::dup2(out, 1) < 0 || ::dup2(err, 2) < 0) ::_exit(121);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) ::signal(sig, SIG_DFL);
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  ::execv(cargv[0], cargv.data());
  ::_exit(122);
}

/// The child's wait status, or nothing when it has not ended within `guard` (it is killed then).
std::optional<int> waitFor(pid_t pid, std::chrono::seconds guard) {
  const auto end = std::chrono::steady_clock::now() + guard;
  int status = 0;
  while (std::chrono::steady_clock::now() < end) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return status;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return std::nullopt;
}

/// Waits until the process `pid` blocks `sig` in its main thread, which voxprm does first thing
/// in main() before it starts the watcher thread (read from /proc/<pid>/status's SigBlk mask).
/// Before that, loading the shared libraries can take a good part of a second on a loaded
/// machine, and a signal then would end the process by its default action. False when the
/// process ended or did not get there within `guard`.
bool waitUntilBlocked(pid_t pid, int sig, std::chrono::seconds guard) {
  const auto end = std::chrono::steady_clock::now() + guard;
  const std::uint64_t bit = std::uint64_t{1} << (sig - 1);
  while (std::chrono::steady_clock::now() < end) {
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(status, line)) {
      if (line.rfind("SigBlk:", 0) == 0) {
        if (std::stoull(line.substr(7), nullptr, 16) & bit) return true;
        break;
      }
    }
    int st = 0;
    if (::waitpid(pid, &st, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

/// Every path under `dir` whose name holds ".tmp." (writeFileAtomic's temporaries).
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos)
      found.push_back(e.path().string());
  return found;
}

/// A folder for one case, holding the files `fixture` makes; the old outputs' bytes are read
/// back by the case.
fs::path caseDir(const std::string& name) {
  const fs::path dir = scratchDir() / ("signal_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct StopCase {
  std::string name;
  std::vector<std::string> args;   ///< a command that runs far longer than the signal's moment
  std::vector<std::string> fresh;  ///< outputs (files or folders) that must not exist after
  std::string old_file;            ///< an output it would replace, made first by `fixture`
  std::vector<std::string> fixture;
  std::string rows_file{};  ///< a table written row by row: kept, every line of it whole
};

std::vector<StopCase> stopCases() {
  return {
      // Uniform samples do not solve bugtrap's narrow exit in minutes: the signal lands in the
      // planning loop (the voxel map of the default sampler would be ready within 0.1 s).
      {"Plan",
       {"plan", kData + "bugtrap.cfg", "--sampler", "uniform", "--threads", "1", "--time-limit",
        "600", "--out", "p.path", "--slices", "slices"},
       {"p.path", "slices"},
       {},
       {}},
      {"RoadmapBuild",
       {"roadmap", "build", kData + "Easy.cfg", "--time-limit", "600", "--out", "old.vxr"},
       {},
       "old.vxr",
       {"roadmap", "build", kData + "Easy.cfg", "--samples", "100", "--out", "old.vxr", "-q"}},
      // The roadmap from uniform samples never reaches bugtrap's goal: --grow grows and
      // re-queries until the time limit, and would then save the grown roadmap over old.vxr.
      {"QueryGrow",
       {"query", "old.vxr", "--start", "17.18",        "0.89", "-4.62", "0",     "0",
        "0",     "1",       "--goal",  "45.18",        "0.89", "-4.62", "0",     "0",
        "0",     "1",       "--grow",  "--time-limit", "600",  "--out", "q.path"},
       {"q.path"},
       "old.vxr",
       {"roadmap", "build", kData + "bugtrap.cfg", "--sampler", "uniform", "--samples", "200",
        "--out", "old.vxr", "-q"}},
      // runs.csv gets each run's row as the run ends: the finished runs stay (for --resume).
      {"Bench",
       {"bench", kData + "Easy.cfg", "--no-ompl", "--runs", "1000", "--out-dir", "bench/out"},
       {"bench/out/summary.md", "bench/out/report.html", "bench/out/Easy.log"},
       {},
       {},
       "bench/out/runs.csv"},
      // Apartment at 800 voxels along its longest side with the medial distance, on one thread:
      // the distance fields and medial axis of about 117 million voxels, seconds of work even on
      // an idle machine (5 s here).
      {"Voxelize",
       {"voxelize", kData + "Apartment.cfg", "--resolution", "800", "--medial-distance",
        "--threads", "1", "--out-dir", "vox"},
       {"vox"},
       {},
       {}},
  };
}

void PrintTo(const StopCase& c, std::ostream* os) { *os << c.name; }

class StopTest : public ::testing::TestWithParam<std::tuple<StopCase, int>> {};

TEST_P(StopTest, ExitsWithTheSignalAndLeavesNoPartialOutput) {
  const auto& [c, sig] = GetParam();
  const std::string sig_name = sig == SIGINT ? "SIGINT" : "SIGTERM";
  const fs::path dir = caseDir(c.name + sig_name);
  std::string old_bytes;
  if (!c.fixture.empty()) {
    std::string args;
    for (const auto& a : c.fixture) args += testing::quoted(a) + " ";
    const auto made = runVoxprm(args, dir);
    ASSERT_EQ(made.status, 0) << made.err;
    old_bytes = slurp(dir / c.old_file);
    ASSERT_FALSE(old_bytes.empty());
  }
  // A random moment after the process has set up its signal handling, from a seed fixed per case
  // so that a failure can be run again.
  std::mt19937_64 rng(std::hash<std::string>{}(c.name) ^ static_cast<std::uint64_t>(sig));
  const double delay_s = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  SCOPED_TRACE(c.name + " " + sig_name + " " + std::to_string(delay_s) +
               " s after it blocked the signal");

  const pid_t pid = spawn(c.args, dir);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(waitUntilBlocked(pid, sig, std::chrono::seconds(30)))
      << "the command did not block " << sig_name << ": " << slurp(dir / "stderr.txt");
  std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
  int early = 0;
  ASSERT_EQ(::waitpid(pid, &early, WNOHANG), 0)
      << "the command ended before the signal: " << slurp(dir / "stderr.txt");
  ASSERT_EQ(::kill(pid, sig), 0);
  const auto status = waitFor(pid, std::chrono::seconds(60));
  ASSERT_TRUE(status.has_value()) << "did not stop within 60 s of " << sig_name;
  ASSERT_TRUE(WIFEXITED(*status)) << "ended by signal " << WTERMSIG(*status);
  EXPECT_EQ(WEXITSTATUS(*status), 128 + sig);
  EXPECT_EQ(slurp(dir / "stderr.txt"), "voxprm: stopped by " + sig_name + "\n");
  EXPECT_EQ(slurp(dir / "stdout.txt"), "");
  for (const auto& f : c.fresh) {
    EXPECT_FALSE(fs::exists(dir / f)) << f;
  }
  if (!c.old_file.empty()) {
    EXPECT_TRUE(slurp(dir / c.old_file) == old_bytes) << c.old_file << " changed";
  }
  if (!c.rows_file.empty()) {
    const std::string rows = slurp(dir / c.rows_file);
    ASSERT_FALSE(rows.empty()) << c.rows_file;
    EXPECT_EQ(rows.back(), '\n') << c.rows_file << " ends within a row";
  }
  EXPECT_EQ(temporaries(dir), std::vector<std::string>{});
}

INSTANTIATE_TEST_SUITE_P(Commands, StopTest,
                         ::testing::Combine(::testing::ValuesIn(stopCases()),
                                            ::testing::Values(SIGINT, SIGTERM)),
                         [](const auto& info) {
                           return std::get<0>(info.param).name +
                                  (std::get<1>(info.param) == SIGINT ? "Int" : "Term");
                         });

// `voxprm plan ... --json | head -c 10`: the reader closes the pipe, the report's write raises
// SIGPIPE, and the process ends by it (as `cat` would) without a word on stderr. The path was
// written before the report, so it is whole: byte-equal to the same run's path with stdout open.
TEST(StopTest, SigpipeOnStdoutEndsQuietlyWithTheOutputWhole) {
  const fs::path dir = caseDir("Sigpipe");
  const std::string easy = testing::quoted(kData + "Easy.cfg");
  const auto ref = runVoxprm("plan " + easy + " --seed 3 --json --out ref.path -q", dir);
  ASSERT_EQ(ref.status, 0) << ref.err;

  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  ::close(fds[0]);  // no reader: the first write to stdout raises SIGPIPE
  const pid_t pid =
      spawn({"plan", kData + "Easy.cfg", "--seed", "3", "--json", "--out", "p.path"}, dir, fds[1]);
  ::close(fds[1]);
  const auto status = waitFor(pid, std::chrono::seconds(120));
  ASSERT_TRUE(status.has_value());
  ASSERT_TRUE(WIFSIGNALED(*status)) << "exit status " << WEXITSTATUS(*status);
  EXPECT_EQ(WTERMSIG(*status), SIGPIPE);
  EXPECT_EQ(slurp(dir / "stderr.txt"), "");
  EXPECT_TRUE(slurp(dir / "p.path") == slurp(dir / "ref.path"));
  EXPECT_EQ(temporaries(dir), std::vector<std::string>{});
}

}  // namespace
}  // namespace voxprm
