#include "voxprm/core/file_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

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

void writeFileAtomic(const std::filesystem::path& file, const std::string& contents) {
  const std::string name = file.string();
  const std::string tmp = name + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError("cannot write '" + name + "': " + std::strerror(errno));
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

}  // namespace voxprm
