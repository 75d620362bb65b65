// Stopping work early: a Deadline's stop token, and the clean-up of partial output that the
// CLI's signal thread runs before it ends the process (core/file_io.h).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stop_token>
#include <string>
#include <thread>

#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/core/timer.h"

namespace voxprm {
namespace {

namespace fs = std::filesystem;

TEST(Deadline, AStopRequestExpiresItAtOnce) {
  std::stop_source source;
  const Deadline d(3600.0, source.get_token());
  EXPECT_FALSE(d.expired());
  EXPECT_FALSE(d.stopped());
  EXPECT_GT(d.remaining(), 3500.0);
  std::thread([&] { source.request_stop(); }).join();  // from another thread, as Python does
  EXPECT_TRUE(d.expired());
  EXPECT_TRUE(d.stopped());
  EXPECT_EQ(d.remaining(), 0.0);
}

TEST(Deadline, WithoutATokenOnlyTimeEndsIt) {
  EXPECT_FALSE(Deadline(3600.0).expired());
  EXPECT_FALSE(Deadline(3600.0).stopped());
  EXPECT_TRUE(Deadline(0.0).expired());
  EXPECT_FALSE(Deadline(0.0).stopped());
  EXPECT_TRUE(Deadline(-1.0).expired());
}

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("voxprm_stop_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(OutputFolders, CreatesTheMissingParentsAndAcceptsAnExistingFolder) {
  const fs::path dir = scratch("create");
  (void)createFolder(dir / "a" / "b" / "c");
  EXPECT_TRUE(fs::is_directory(dir / "a" / "b" / "c"));
  (void)createFolder(dir / "a" / "b");  // exists: nothing to do
  std::ofstream(dir / "file") << "x";
  EXPECT_THROW((void)createFolder(dir / "file" / "sub"), OutputError);
  try {
    (void)createFolder(dir / "file");
    FAIL() << "a file is no folder";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot create folder '" + (dir / "file").string() + "': Not a directory");
  }
  fs::remove_all(dir.parent_path());
}

// In a child process (the clean-up keeps its lock until the process ends): the folders it made
// go when they are empty, deepest first, and stay when they hold a finished file; folders that
// existed before are never touched.
TEST(OutputFolders, TheSignalCleanUpRemovesOnlyTheEmptyFoldersItMade) {
  const fs::path dir = scratch("cleanup");
  fs::create_directories(dir / "existing");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    try {
      (void)createFolder(dir / "existing" / "new" / "deeper");
      (void)createFolder(dir / "kept");
      writeFileAtomic(dir / "kept" / "done.txt", "whole");
    } catch (...) {
      ::_exit(3);
    }
    removePartialOutputBeforeExit();
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  EXPECT_TRUE(fs::is_directory(dir / "existing"));
  EXPECT_FALSE(fs::exists(dir / "existing" / "new"));
  EXPECT_TRUE(fs::exists(dir / "kept" / "done.txt"));
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::recursive_directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 3U);  // existing, kept, kept/done.txt: no temporary left
  fs::remove_all(dir.parent_path());
}

// A writer thread replaces a 64 MB file over and over (each write flushed to disk, so most of the
// time is spent inside a write) while the main thread runs the clean-up 50 ms in and ends the
// process: no temporary file is left, and the file is absent or whole.
TEST(OutputFolders, TheSignalCleanUpRemovesTheTemporaryOfAWriteInFlight) {
  const fs::path dir = scratch("inflight");
  const std::string bytes(64 << 20, 'v');
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::thread([&] {
      for (;;) writeFileAtomic(dir / "big.bin", bytes);
    }).detach();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    removePartialOutputBeforeExit();
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename(), "big.bin");
  if (fs::exists(dir / "big.bin")) {
    EXPECT_EQ(fs::file_size(dir / "big.bin"), bytes.size());
  }
  fs::remove_all(dir.parent_path());
}

}  // namespace
}  // namespace voxprm
