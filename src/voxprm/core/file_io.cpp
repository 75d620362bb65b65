#include "voxprm/core/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <vector>

#include "voxprm/core/error.h"

namespace voxprm {

std::string readFile(const std::filesystem::path& file, const std::string& what) {
  const std::string name = file.string();
  std::error_code ec;
  const auto st = std::filesystem::status(file, ec);
  if (!std::filesystem::exists(st))
    throw InputError("cannot read " + what + " '" + name + "': no such file");
  if (std::filesystem::is_directory(st))
    throw InputError("cannot read " + what + " '" + name + "': it is a directory");
  // A FIFO or a device (/dev/zero) would block or never end.
  if (!std::filesystem::is_regular_file(st))
    throw InputError("cannot read " + what + " '" + name + "': not a regular file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError("cannot read " + what + " '" + name + "': " + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError("cannot read " + what + " '" + name + "': read error");
  return s.str();
}

namespace {

std::atomic<std::uint64_t> g_writes{0};

/// The temporary files and created folders of this process, for removePartialOutputBeforeExit.
/// A temporary file is created (O_EXCL) and recorded under one lock, so that a signal's clean-up,
/// which takes the lock and keeps it, either sees the file or runs before it exists.
struct OutputRegistry {
  std::mutex mutex;
  std::vector<std::string> temporaries;
  std::vector<std::filesystem::path> folders;  // in creation order: parents first
};

OutputRegistry& registry() {
  static OutputRegistry* r = new OutputRegistry;  // never destroyed: usable until _exit
  return *r;
}

/// Opens a new temporary file and records it; -1 (errno set) when it cannot be created.
int openTemporary(const std::string& tmp) {
  OutputRegistry& r = registry();
  const std::lock_guard lock(r.mutex);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd >= 0) r.temporaries.push_back(tmp);
  return fd;
}

/// Forgets a temporary file that was renamed into place or removed.
void forgetTemporary(const std::string& tmp) {
  OutputRegistry& r = registry();
  const std::lock_guard lock(r.mutex);
  std::erase(r.temporaries, tmp);
}

[[noreturn]] void cannotWrite(const std::string& name, int error) {
  throw OutputError("cannot write '" + name + "': " + std::strerror(error));
}

/// Writes all of `contents` to `fd`; the errno of the failure, or 0.
int writeAll(int fd, const std::string& contents) {
  const char* p = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    if (n == 0) return EIO;  // a regular file takes at least one byte or fails
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return 0;
}

}  // namespace

void writeFileAtomic(const std::filesystem::path& file, const std::string& contents) {
  const std::string name = file.string();
  // A device or FIFO (/dev/null) is written in place: renaming over it would replace it.
  struct stat st {};
  if (::stat(name.c_str(), &st) == 0 && (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode))) {
    const int fd = ::open(name.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) cannotWrite(name, errno);
    const int error = writeAll(fd, contents);
    if (::close(fd) != 0 && error == 0) cannotWrite(name, errno);
    if (error != 0) cannotWrite(name, error);
    return;
  }
  // Unique per process and per call (threads, or one process writing one file twice), and
  // O_EXCL: no two writers ever share a temporary file.
  const std::string tmp = name + ".tmp." + std::to_string(::getpid()) + "." +
                          std::to_string(g_writes.fetch_add(1, std::memory_order_relaxed));
  const int fd = openTemporary(tmp);
  if (fd < 0) cannotWrite(name, errno);
  struct Forget {  // on every way out: renamed into place, or removed after a failure
    const std::string& tmp;
    ~Forget() { forgetTemporary(tmp); }
  } forget{tmp};
  auto fail = [&](int error, bool still_open) {
    if (still_open) ::close(fd);
    ::unlink(tmp.c_str());
    cannotWrite(name, error);
  };
  // A file-size limit (SIGXFSZ ignored) fails a write with EFBIG, a full disk with ENOSPC; a
  // delayed allocation failure (NFS, quotas) may only show at fsync or close.
  if (const int error = writeAll(fd, contents)) fail(error, true);
  if (::fsync(fd) != 0) fail(errno, true);
  if (::close(fd) != 0) fail(errno, false);
  if (::rename(tmp.c_str(), name.c_str()) != 0) fail(errno, false);
  // The rename itself lasts through a power loss once the folder is flushed too. Best effort:
  // the file is complete and in place either way.
  const auto dir = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
}

AppendFile::AppendFile(const std::filesystem::path& file, std::uintmax_t keep_bytes)
    : name_(file.string()) {
  fd_ = ::open(name_.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) cannotWrite(name_, errno);
  if (::ftruncate(fd_, static_cast<off_t>(keep_bytes)) != 0 || ::lseek(fd_, 0, SEEK_END) < 0) {
    const int error = errno;
    ::close(fd_);
    cannotWrite(name_, error);
  }
  size_ = keep_bytes;
}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);
}

void AppendFile::append(const std::string& text) {
  OutputRegistry& r = registry();
  const std::lock_guard lock(r.mutex);
  if (const int error = writeAll(fd_, text)) {
    // Whole pieces only: what part of this one was written goes again.
    (void)::ftruncate(fd_, static_cast<off_t>(size_));
    (void)::lseek(fd_, 0, SEEK_END);
    cannotWrite(name_, error);
  }
  size_ += text.size();
}

std::filesystem::path createFolder(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::vector<fs::path> missing;  // deepest first
  std::error_code ec;
  for (fs::path p = dir; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  OutputRegistry& r = registry();
  std::vector<fs::path> made;  // outermost first
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    const std::lock_guard lock(r.mutex);
    if (::mkdir(it->c_str(), 0755) == 0) {
      r.folders.push_back(*it);
      made.push_back(*it);
    } else if (errno != EEXIST) {  // EEXIST: another process made it meanwhile
      const int error = errno;
      // Nothing half-made stays: the folders this call made are empty.
      for (auto m = made.rbegin(); m != made.rend(); ++m) ::rmdir(m->c_str());
      throw OutputError("cannot create folder '" + dir.string() + "': " + std::strerror(error));
    }
  }
  const fs::path outermost = made.empty() ? fs::path() : made.front();
  if (!fs::is_directory(dir, ec))
    throw OutputError("cannot create folder '" + dir.string() + "': " + std::strerror(ENOTDIR));
  return outermost;
}

void removePartialOutputBeforeExit() noexcept {
  OutputRegistry& r = registry();
  r.mutex.lock();  // kept: the process ends next
  for (const std::string& tmp : r.temporaries) ::unlink(tmp.c_str());
  for (auto it = r.folders.rbegin(); it != r.folders.rend(); ++it) ::rmdir(it->c_str());
}

}  // namespace voxprm
