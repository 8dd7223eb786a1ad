#include "tread/core/InputFile.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace tread {
namespace {

std::string whatItIs(mode_t mode) {
  if (S_ISDIR(mode)) return "is a folder, not a file";
  const std::string type = fileTypeText(mode);
  return type == "not a regular file" ? "is " + type : "is " + type + ", not a regular file";
}

Status statFailure(const std::string& path, int err) {
  if (err == ENOENT) {
    struct stat link {};
    if (::lstat(path.c_str(), &link) == 0 && S_ISLNK(link.st_mode))
      return Status::notFound(path + ": is a symbolic link to a missing file");
    return Status::notFound(path + ": no such file");
  }
  if (err == ELOOP)
    return Status::badInput(path + ": symbolic link loop (too many levels of symbolic links)");
  if (err == ENOTDIR) return Status::badInput(path + ": a part of the path is not a folder");
  return Status::badInput(path + ": cannot examine: " + std::strerror(err));
}

}  // namespace

std::string fileTypeText(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

Status checkInputFile(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return statFailure(path, errno);
  if (!S_ISREG(st.st_mode)) return Status::badInput(path + ": " + whatItIs(st.st_mode));
  return Status::ok();
}

Expected<std::string> readInputFile(const std::string& path, uint64_t max_bytes) {
  // Checked before opening: opening a device or a FIFO can itself have effects (or block, without
  // O_NONBLOCK); the open descriptor is checked again below in case the path changed in between.
  if (Status s = checkInputFile(path); !s) return s;
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    if (err == EACCES || err == EPERM) return Status::badInput(path + ": cannot open: " + std::strerror(err));
    return statFailure(path, err);
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const mode_t mode = st.st_mode;
    ::close(fd);
    return Status::badInput(path + ": " + whatItIs(mode));
  }
  const auto size = static_cast<uint64_t>(st.st_size);
  if (size > max_bytes) {
    ::close(fd);
    return Status::badInput(path + ": " + std::to_string(size) + " bytes, more than the " +
                            std::to_string(max_bytes) + " bytes accepted for this kind of file");
  }
  std::string out;
  out.resize(static_cast<size_t>(size));
  size_t got = 0;
  while (true) {
    if (got == out.size()) {
      // The file may have grown since fstat: read on in steps, within the bound.
      if (out.size() >= max_bytes) {
        char probe = 0;
        const ssize_t n = ::read(fd, &probe, 1);
        if (n == 0) break;
        if (n < 0 && errno == EINTR) continue;
        ::close(fd);
        if (n < 0) return Status::ioError(path + ": read failed: " + std::strerror(errno));
        return Status::badInput(path + ": more than the " + std::to_string(max_bytes) +
                                " bytes accepted for this kind of file");
      }
      const uint64_t grown = std::min<uint64_t>(max_bytes, std::max<uint64_t>(out.size() * 2, 4096));
      out.resize(static_cast<size_t>(grown));
    }
    const ssize_t n = ::read(fd, out.data() + got, out.size() - got);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      return Status::ioError(path + ": read failed: " + std::strerror(err));
    }
    got += static_cast<size_t>(n);
  }
  ::close(fd);
  out.resize(got);
  return out;
}

}  // namespace tread
