// writeFileAtomic, AppendFile and createFolder under failures and concurrent writers, and
// requireMemory under an address-space limit (the CLI's end-to-end cases: tests/cli/disk_test.cpp).
#include "voxprm/core/file_io.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "../support/input_error.h"
#include "voxprm/core/memory.h"

#if defined(__SANITIZE_ADDRESS__)
#define VOXPRM_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VOXPRM_TEST_ASAN 1
#endif
#endif

namespace voxprm {
namespace {

namespace fs = std::filesystem;
using testing::messageOf;

/// A fresh folder `name` in this test process's scratch folder, which is removed at exit.
fs::path scratch(const std::string& name) {
  struct Root {
    fs::path path = fs::temp_directory_path() / ("voxprm_file_io_" + std::to_string(::getpid()));
    ~Root() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static const Root root;
  const fs::path d = root.path / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  return out;
}

/// Lowers one soft limit of this process for a scope (and ignores SIGXFSZ meanwhile).
class SoftLimit {
 public:
  SoftLimit(int resource, rlim_t value) : resource_(resource) {
    ::getrlimit(resource_, &saved_);
    const rlimit lowered{value, saved_.rlim_max};
    ok_ = ::setrlimit(resource_, &lowered) == 0;
    old_xfsz_ = ::signal(SIGXFSZ, SIG_IGN);
  }
  SoftLimit(const SoftLimit&) = delete;
  SoftLimit& operator=(const SoftLimit&) = delete;
  ~SoftLimit() {
    ::setrlimit(resource_, &saved_);
    ::signal(SIGXFSZ, old_xfsz_);
  }
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  int resource_;
  rlimit saved_{};
  bool ok_{false};
  void (*old_xfsz_)(int){};
};

TEST(FileIo, ThreadsWritingOneFileLeaveOneWholeFile) {
  const fs::path d = scratch("threads");
  const fs::path file = d / "same.bin";
  constexpr int kThreads = 4, kWrites = 40;
  std::vector<std::string> contents;
  for (int t = 0; t < kThreads; ++t) contents.emplace_back(256 * 1024, static_cast<char>('a' + t));
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < kWrites; ++i) writeFileAtomic(file, contents[t]);
    });
  for (auto& t : threads) t.join();
  const std::string now = slurp(file);
  EXPECT_NE(std::find(contents.begin(), contents.end(), now), contents.end())
      << now.size() << " bytes";
  EXPECT_EQ(entries(d), std::vector<std::string>{"same.bin"});
}

TEST(FileIo, AWriteBeyondTheFileSizeLimitFailsAndLeavesNothing) {
  const fs::path d = scratch("fsize");
  const fs::path file = d / "big.bin";
  std::string message;
  {
    const SoftLimit limit(RLIMIT_FSIZE, 1000);
    ASSERT_TRUE(limit.ok());
    message = messageOf([&] { writeFileAtomic(file, std::string(10000, 'x')); });
  }
  EXPECT_EQ(message, "cannot write '" + file.string() + "': File too large");
  EXPECT_EQ(entries(d), std::vector<std::string>{});
  // An old file stays as it was.
  writeFileAtomic(file, "old");
  {
    const SoftLimit limit(RLIMIT_FSIZE, 1000);
    EXPECT_THROW(writeFileAtomic(file, std::string(10000, 'x')), OutputError);
  }
  EXPECT_EQ(slurp(file), "old");
  EXPECT_EQ(entries(d), std::vector<std::string>{"big.bin"});
}

// AppendFile: each piece is on the disk when append returns (another reader sees it at once);
// opening keeps the first keep_bytes bytes; a piece cut short by the file-size limit goes whole,
// the file as it was before the call, and the next piece that fits is appended after it.
TEST(FileIo, AppendFileKeepsWholePiecesOnly) {
  const fs::path d = scratch("append");
  const fs::path file = d / "rows.csv";
  {
    AppendFile rows(file, 0);
    rows.append("a,b\n");
    EXPECT_EQ(slurp(file), "a,b\n");
    rows.append("1,2\n");
    EXPECT_EQ(slurp(file), "a,b\n1,2\n");
    EXPECT_EQ(rows.size(), 8u);
  }
  {
    AppendFile rows(file, 8);  // as it is
    rows.append("3,4\n");
  }
  EXPECT_EQ(slurp(file), "a,b\n1,2\n3,4\n");
  {
    std::ofstream(file, std::ios::app) << "5,";  // a row cut short
    AppendFile rows(file, 12);
    EXPECT_EQ(slurp(file), "a,b\n1,2\n3,4\n");
    const SoftLimit limit(RLIMIT_FSIZE, 20);
    ASSERT_TRUE(limit.ok());
    EXPECT_EQ(messageOf([&] { rows.append(std::string(10, 'x') + "\n"); }),
              "cannot write '" + file.string() + "': File too large");
    EXPECT_EQ(slurp(file), "a,b\n1,2\n3,4\n");
    rows.append("6,7\n");
    EXPECT_EQ(rows.size(), 16u);
  }
  EXPECT_EQ(slurp(file), "a,b\n1,2\n3,4\n6,7\n");
  EXPECT_EQ(entries(d), std::vector<std::string>{"rows.csv"});
  // Keeping nothing empties an old file.
  { AppendFile rows(file, 0); }
  EXPECT_EQ(slurp(file), "");
}

TEST(FileIo, AFifoIsWrittenInPlaceNotReplaced) {
  // As /dev/null: a rename over it would put a regular file in its place.
  const fs::path d = scratch("fifo");
  const fs::path fifo = d / "out.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  std::string got;
  std::thread reader([&] { got = slurp(fifo); });
  writeFileAtomic(fifo, "whole contents\n");
  reader.join();
  EXPECT_EQ(got, "whole contents\n");
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(entries(d), std::vector<std::string>{"out.fifo"});
}

TEST(FileIo, CreateFolderReportsTheReasonAndLeavesNothingHalfMade) {
  const fs::path d = scratch("folders");
  writeFileAtomic(d / "afile", "x");
  EXPECT_EQ(messageOf([&] { (void)createFolder(d / "afile" / "x"); }),
            "cannot create folder '" + (d / "afile" / "x").string() + "': Not a directory");
  EXPECT_EQ(createFolder(d / "a" / "b" / "c"), d / "a");  // the outermost one it made
  EXPECT_TRUE(fs::is_directory(d / "a" / "b" / "c"));
  EXPECT_EQ(createFolder(d / "a" / "b"), fs::path());  // there already
}

TEST(Memory, AnAddressSpaceLimitBoundsRequireMemory) {
#ifdef VOXPRM_TEST_ASAN
  GTEST_SKIP() << "ASan's shadow memory does not fit under an address-space limit";
#endif
  EXPECT_EQ(messageOf([] { requireMemory(1ULL << 30, 8ULL << 30, "grid"); }), "<no InputError>");
  // Room for 256 MiB more than this process has mapped now, rounded to whole MiB.
  const auto before = addressSpaceLimit();
  ASSERT_FALSE(before.has_value()) << "an address-space limit is set already";
  std::ifstream status("/proc/self/status");
  std::uint64_t vm_kb = 0;
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmSize:", 0) == 0) vm_kb = std::stoull(line.substr(7));
  ASSERT_GT(vm_kb, 0u);
  const rlim_t limit = ((vm_kb >> 10) + 256) << 20;
  std::string over, under, both;
  std::uint64_t budget = 0;
  {
    const SoftLimit as(RLIMIT_AS, limit);
    ASSERT_TRUE(as.ok());
    over = messageOf([] { requireMemory(1ULL << 30, 8ULL << 30, "grid", "a detail"); });
    under = messageOf([] { requireMemory(64ULL << 20, 8ULL << 30, "grid"); });
    both = messageOf([] { requireMemory(1ULL << 30, 1ULL << 20, "grid"); });
    budget = memoryBudgetBytes(8ULL << 30);
  }
  EXPECT_EQ(over,
            "grid needs 1.00 GiB (a detail), more than the address space left under the "
            "limit of " +
                formatBytes(limit) + " (ulimit -v)");
  EXPECT_EQ(under, "<no InputError>");
  EXPECT_GT(budget, 128ULL << 20);
  EXPECT_LE(budget, 256ULL << 20);
  // The configured limit is named first when both refuse.
  EXPECT_EQ(both, "grid needs 1.00 GiB, more than the memory limit of 1.00 MiB");
}

}  // namespace
}  // namespace voxprm
