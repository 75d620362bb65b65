// `voxprm bench` under `mpirun -n 2` against the same bench in one process: the same runs.csv
// rows in the same order (the clock's columns aside), the same summary.md but for its times,
// the same saved paths, every problem's OMPL log; a job stopped by SIGTERM leaves whole rows and
// no temporary file, and --resume under mpirun then runs only the missing runs; bad input, and
// a failure on another rank mid-sweep, are one voxprm line (rank 0's) and status 2. Every test
// exits 77 (ctest: skipped) when this build has no MPI or mpirun is missing.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../cli/cli_runner.h"
#include "../support/csv_reader.h"

namespace voxprm {
namespace {

namespace fs = std::filesystem;
const fs::path kData = VOXPRM_DATA_DIR "/omplapp";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

using testing::readCsv;

// The clock's columns: times, memory and the start.
bool timing(const std::string& column) {
  return (column.ends_with("_s") && column != "time_limit_s") || column == "memory_mb" ||
         column == "started_at";
}

/// The rows of OUT/runs.csv with the clock's columns blanked, and the header.
std::vector<std::vector<std::string>> rowsBarTiming(const fs::path& dir) {
  auto rows = readCsv(slurp(dir / "runs.csv"));
  if (rows.empty()) return rows;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r].size(), rows[0].size()) << "row " << r << " of " << dir;
    for (std::size_t c = 0; c < rows[0].size() && c < rows[r].size(); ++c)
      if (timing(rows[0][c])) rows[r][c].clear();  // (not = "-": GCC 12's -Wrestrict misfires)
  }
  return rows;
}

/// summary.md's lines with the cells of its time columns blanked.
std::vector<std::string> summaryBarTiming(const fs::path& dir) {
  std::vector<std::string> out;
  std::istringstream in(slurp(dir / "summary.md"));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::size_t at = 0;
    for (std::size_t bar; (bar = line.find('|', at)) != std::string::npos; at = bar + 1)
      cells.push_back(line.substr(at, bar - at));
    cells.push_back(line.substr(at));
    // | problem | planner | sampler | threads | solved | time | simplify | ...: cells 6 and 7.
    if (cells.size() > 8 && !line.starts_with("|---"))
      for (const std::size_t c : {6u, 7u})
        if (cells[1] != " problem ") cells[c] = "-";
    std::string joined;
    for (std::size_t i = 0; i < cells.size(); ++i) joined += (i ? "|" : "") + cells[i];
    out.push_back(joined);
  }
  return out;
}

std::string mpirunPrefix(int ranks) {
  return std::string(VOXPRM_MPIEXEC) + " --allow-run-as-root --oversubscribe -n " +
         std::to_string(ranks) + " ";
}

/// `mpirun -n <ranks> voxprm <args>` in the scratch folder: status, stdout, stderr.
testing::CliRun runMpi(int ranks, const std::string& args) {
  const auto err_file = testing::scratchDir() / "mpi_stderr.txt";
  const std::string cmd = "cd " + testing::quoted(testing::scratchDir()) +
                          " && timeout -k 10 300 " + mpirunPrefix(ranks) +
                          testing::quoted(VOXPRM_CLI_PATH) + " " + args + " 2>" +
                          testing::quoted(err_file);
  testing::CliRun r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) r.out.append(buf, n);
  const int st = ::pclose(pipe);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.err = slurp(err_file);
  return r;
}

/// Two small problems, two samplers, three runs each, one thread per run (two ranks on two
/// cores), paths saved.
std::string benchArgs(const fs::path& out, int runs = 3) {
  return "bench " + testing::quoted(kData / "Easy.cfg") + " " +
         testing::quoted(kData / "cubicles.cfg") + " --no-ompl --runs " + std::to_string(runs) +
         " --seed 5 --time-limit " + testing::scaledSeconds(20) +
         " --ours uniform voxel --threads 1 --save-paths --json -q --out-dir " +
         testing::quoted(out);
}

std::vector<std::string> files(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    out.push_back(fs::relative(e.path(), dir).string());
  std::sort(out.begin(), out.end());
  return out;
}

/// The lines of `text` that voxprm printed (mpirun adds its own reports).
std::vector<std::string> voxprmLines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.starts_with("voxprm:")) out.push_back(line);
  return out;
}

/// One process's bench, the reference (once per test process).
const fs::path& reference() {
  static const fs::path dir = [] {
    const fs::path d = testing::scratchDir() / "one-process";
    const testing::CliRun r = testing::runVoxprm(benchArgs(d));
    EXPECT_EQ(r.status, 0) << r.err;
    return d;
  }();
  return dir;
}

TEST(BenchMpi, TwoRanksWriteOneProcesssRowsSummaryPathsAndLogs) {
  const fs::path& one = reference();
  const fs::path two = testing::scratchDir() / "two-ranks";
  const testing::CliRun r = runMpi(2, benchArgs(two));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // one report: rank 0's alone
  EXPECT_EQ(j["runs"], 12);
  EXPECT_EQ(j["runs_resumed"], 0);

  const auto rows = rowsBarTiming(two);
  ASSERT_EQ(rows.size(), 13u);  // the header and 2 problems x 2 samplers x 3 runs
  EXPECT_EQ(rows, rowsBarTiming(one));
  EXPECT_EQ(summaryBarTiming(two), summaryBarTiming(one));
  // Every file one process writes, no other (no temporary, no per-rank part), and the same
  // paths, byte for byte.
  EXPECT_EQ(files(two), files(one));
  for (const std::string& f : files(one))
    if (f.ends_with(".path")) {
      EXPECT_EQ(slurp(two / f), slurp(one / f)) << f;
    }
  for (const char* log : {"Easy.log", "cubicles.log"}) {
    const std::string text = slurp(two / log);
    EXPECT_NE(text.find("\nvoxprm-portfolio uniform t1\n"), std::string::npos) << log;
    EXPECT_NE(text.find("\nvoxprm-portfolio voxel t1\n"), std::string::npos) << log;
    std::size_t three = 0;
    for (std::size_t at = 0; (at = text.find("\n3 runs\n", at)) != std::string::npos; ++at) ++three;
    EXPECT_EQ(three, 2u) << log;
    // The same lines as one process's log, but for the clock's values.
    const std::string theirs = slurp(one / log);
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'),
              std::count(theirs.begin(), theirs.end(), '\n'))
        << log;
  }
}

TEST(BenchMpi, ResumeUnderMpiRunsOnlyTheMissingRows) {
  const fs::path& one = reference();
  const fs::path part = testing::scratchDir() / "two-ranks-cut";
  ASSERT_EQ(runMpi(2, benchArgs(part)).status, 0);
  // A job that died after five rows, within the sixth.
  std::string kept;
  {
    const std::string text = slurp(part / "runs.csv");
    std::size_t end = 0;
    for (int i = 0; i < 6; ++i) end = text.find('\n', end) + 1;
    kept = text.substr(0, end);
  }
  std::ofstream(part / "runs.csv", std::ios::binary | std::ios::trunc) << kept << "Easy,voxprm-p";
  fs::remove(part / "summary.md");
  const testing::CliRun r = runMpi(2, benchArgs(part) + " --resume");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["runs"], 12);
  EXPECT_EQ(j["runs_resumed"], 5);
  EXPECT_TRUE(slurp(part / "runs.csv").starts_with(kept));  // kept rows byte for byte
  EXPECT_EQ(rowsBarTiming(part), rowsBarTiming(one));
  EXPECT_EQ(summaryBarTiming(part), summaryBarTiming(one));

  // A larger --runs adds the new runs only, in order after the kept rows.
  const std::string before = slurp(part / "runs.csv");
  const testing::CliRun more = runMpi(2, benchArgs(part, 4) + " --resume");
  ASSERT_EQ(more.status, 0) << more.err;
  EXPECT_EQ(nlohmann::json::parse(more.out)["runs_resumed"], 12);
  EXPECT_TRUE(slurp(part / "runs.csv").starts_with(before));
  EXPECT_EQ(rowsBarTiming(part).size(), 17u);
}

TEST(BenchMpi, StoppedJobKeepsWholeRowsAndResumes) {
  const fs::path& one = reference();
  const fs::path dir = testing::scratchDir() / "two-ranks-stopped";
  fs::create_directories(dir);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string cmd = mpirunPrefix(2) + testing::quoted(VOXPRM_CLI_PATH) + " " +
                            benchArgs(dir) + " >/dev/null 2>" +
                            testing::quoted(testing::scratchDir() / "stopped_stderr.txt");
    ::execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ASSERT_GT(pid, 0);
  // SIGTERM to mpirun once the first row is in (mpirun passes it to the ranks).
  for (int i = 0; i < 60000 && readCsv(slurp(dir / "runs.csv")).size() < 2; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ::kill(pid, SIGTERM);
  int st = 0;
  ::waitpid(pid, &st, 0);
  // Whole rows only (rowsBarTiming checks each row's fields), no temporary file.
  const auto rows = rowsBarTiming(dir);
  EXPECT_GE(rows.size(), 2u);
  for (const std::string& f : files(dir)) EXPECT_EQ(f.find(".tmp."), std::string::npos) << f;
  const testing::CliRun r = runMpi(2, benchArgs(dir) + " --resume");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["runs_resumed"], rows.size() - 1);
  // Rows kept in the order they finished, then the rest: the same set as one process's.
  auto sorted = [](std::vector<std::vector<std::string>> v) {
    std::sort(v.begin() + 1, v.end());
    return v;
  };
  EXPECT_EQ(sorted(rowsBarTiming(dir)), sorted(rowsBarTiming(one)));
  EXPECT_EQ(summaryBarTiming(dir), summaryBarTiming(one));
}

TEST(BenchMpi, BadInputIsOneLineAndStatus2) {
  // Rank 0's set-up fails (the option), and --resume's refusal (rank 0 reads runs.csv).
  const fs::path dir = testing::scratchDir() / "two-ranks-bad";
  const testing::CliRun r = runMpi(2, benchArgs(dir) + " --time-limit -1");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "");
  const auto lines = voxprmLines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_TRUE(lines[0].starts_with("voxprm: error: --time-limit")) << lines[0];
  EXPECT_FALSE(fs::exists(dir));

  fs::create_directories(dir);
  std::ofstream(dir / "runs.csv") << "not,a,header\n";
  const testing::CliRun resume = runMpi(2, benchArgs(dir) + " --resume");
  EXPECT_EQ(resume.status, 2);
  const auto resume_lines = voxprmLines(resume.err);
  ASSERT_EQ(resume_lines.size(), 1u) << resume.err;
  EXPECT_TRUE(resume_lines[0].starts_with("voxprm: error: --resume: ")) << resume_lines[0];
  EXPECT_EQ(slurp(dir / "runs.csv"), "not,a,header\n");
}

TEST(BenchMpi, AnotherRanksFailureIsOneLineFromRankZero) {
  // Two app contexts in two working folders: the relative cfg is there for rank 0 only (as on
  // a host without the data), so rank 1 fails once the sweep has started.
  const fs::path here = testing::scratchDir() / "rank-fail-0";
  const fs::path there = testing::scratchDir() / "rank-fail-1";
  fs::create_directories(here);
  fs::create_directories(there);
  for (const char* f : {"Easy.cfg", "Easy_env.dae", "Easy_robot.dae"})
    fs::copy_file(kData / f, here / f, fs::copy_options::overwrite_existing);
  const std::string args = "bench Easy.cfg --no-ompl --runs 2 --seed 5 --time-limit " +
                           testing::scaledSeconds(20) + " --ours uniform --threads 1 -q";
  const std::string cli = testing::quoted(VOXPRM_CLI_PATH);
  const auto err_file = testing::scratchDir() / "rank_fail_stderr.txt";
  // Built by appending: GCC 12's -Wrestrict misfires on the chain of + here.
  std::string cmd = "timeout -k 10 300 ";
  cmd.append(VOXPRM_MPIEXEC).append(" --allow-run-as-root --oversubscribe");
  for (const fs::path& wdir : {here, there})
    cmd.append(wdir == here ? " -n 1 --wdir " : " : -n 1 --wdir ")
        .append(testing::quoted(wdir))
        .append(" ")
        .append(cli)
        .append(" ")
        .append(args);
  cmd.append(" >/dev/null 2>").append(testing::quoted(err_file));
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 2);
  const std::string err = slurp(err_file);
  const auto lines = voxprmLines(err);
  ASSERT_EQ(lines.size(), 1u) << err;
  EXPECT_EQ(lines[0], "voxprm: error: rank 1: cannot read problem file 'Easy.cfg': no such file");
  // Rank 0 alone wrote, whole rows only, no temporary file; rank 1's folder has no output.
  const fs::path out = here / "bench-out";
  for (const auto& row : readCsv(slurp(out / "runs.csv")))
    EXPECT_EQ(row.size(), readCsv(slurp(out / "runs.csv"))[0].size());
  for (const std::string& f : files(out)) EXPECT_EQ(f.find(".tmp."), std::string::npos) << f;
  EXPECT_FALSE(fs::exists(there / "bench-out"));
}

}  // namespace
}  // namespace voxprm

// 77 (ctest's SKIP_RETURN_CODE here) without MPI in the build or without mpirun; listing the
// tests (gtest_discover_tests) works either way.
int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (!::testing::GTEST_FLAG(list_tests)) {
    if (!VOXPRM_TEST_MPI) {
      std::cout << "skipped: this voxprm was built without MPI (VOXPRM_MPI=OFF)\n";
      return 77;
    }
    if (std::string(VOXPRM_MPIEXEC).empty() || ::access(VOXPRM_MPIEXEC, X_OK) != 0) {
      std::cout << "skipped: mpirun ('" VOXPRM_MPIEXEC "') is not installed\n";
      return 77;
    }
  }
  return RUN_ALL_TESTS();
}
