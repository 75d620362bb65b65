#include "voxprm/core/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <vector>

#include "voxprm/core/error.h"

namespace voxprm {
namespace {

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

/// A unique temporary name beside `name`: the process id and a per-process counter, so that
/// two processes or two threads writing the same file never share one.
std::string temporaryName(const std::string& name) {
  static std::atomic<std::uint64_t> counter{0};
  return name + ".tmp." + std::to_string(::getpid()) + "." +
         std::to_string(counter.fetch_add(1, std::memory_order_relaxed));
}

}  // namespace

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

void writeFileAtomic(const std::filesystem::path& file, const std::string& contents) {
  const std::string name = file.string();
  const std::string tmp = temporaryName(name);
  const int fd = openTemporary(tmp);
  if (fd < 0) throw InputError("cannot write '" + name + "': " + std::strerror(errno));
  struct Forget {  // on every way out: renamed into place, or removed after a failure
    const std::string& tmp;
    ~Forget() { forgetTemporary(tmp); }
  } forget{tmp};
  const char* p = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw InputError("cannot write '" + name + "': " + why);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  const int sync_errno = errno;
  if (::close(fd) != 0 || !synced) {
    const std::string why = std::strerror(synced ? errno : sync_errno);
    ::unlink(tmp.c_str());
    throw InputError("cannot write '" + name + "': " + why);
  }
  if (::rename(tmp.c_str(), name.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw InputError("cannot write '" + name + "': " + why);
  }
  // The rename itself lasts through a power loss once the folder is flushed too. Best effort:
  // the file is complete and in place either way.
  const auto dir = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
}

void createOutputFolder(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::vector<fs::path> missing;  // deepest first
  std::error_code ec;
  for (fs::path p = dir; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  OutputRegistry& r = registry();
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    const std::lock_guard lock(r.mutex);
    if (::mkdir(it->c_str(), 0755) == 0) {
      r.folders.push_back(*it);
    } else if (errno != EEXIST) {  // EEXIST: another process made it meanwhile
      throw InputError("cannot create output folder '" + dir.string() +
                       "': " + std::strerror(errno));
    }
  }
  if (!fs::is_directory(dir, ec))
    throw InputError("cannot create output folder '" + dir.string() + "': not a folder");
}

void removePartialOutputBeforeExit() noexcept {
  OutputRegistry& r = registry();
  r.mutex.lock();  // kept: the process ends next
  for (const std::string& tmp : r.temporaries) ::unlink(tmp.c_str());
  for (auto it = r.folders.rbegin(); it != r.folders.rend(); ++it) ::rmdir(it->c_str());
}

}  // namespace voxprm
