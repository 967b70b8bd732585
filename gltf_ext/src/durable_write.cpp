#include "texmesh/durable_write.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "texmesh/user_error.h"

namespace texmesh {

namespace {

UserError cannot_write(const std::filesystem::path& path, int error) {
  return UserError(path.string() + ": cannot write (" + std::strerror(error) + ")");
}

// fsync on a device or a pipe has nothing to sync: not an error.
bool sync_failed(int fd) { return ::fsync(fd) != 0 && errno != EINVAL && errno != EROFS; }

}  // namespace

void write_file_durably(const std::filesystem::path& path, std::span<const std::uint8_t> bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw cannot_write(path, errno);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC;
      ::close(fd);
      throw cannot_write(path, error);
    }
    done += std::size_t(n);
  }
  if (sync_failed(fd)) {
    const int error = errno;
    ::close(fd);
    throw cannot_write(path, error);
  }
  if (::close(fd) != 0) throw cannot_write(path, errno);
}

}  // namespace texmesh
