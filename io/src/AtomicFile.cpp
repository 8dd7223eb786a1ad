#include "tread/io/AtomicFile.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace tread {

AtomicFileWriter::~AtomicFileWriter() {
  abandon();
}

AtomicFileWriter::AtomicFileWriter(AtomicFileWriter&& other) noexcept {
  *this = std::move(other);
}

AtomicFileWriter& AtomicFileWriter::operator=(AtomicFileWriter&& other) noexcept {
  if (this != &other) {
    abandon();  // a writer still open here is dropped, as its destructor would
    path_ = std::move(other.path_);
    tmp_ = std::move(other.tmp_);
    file_ = other.file_;
    other.file_ = nullptr;
  }
  return *this;
}

void AtomicFileWriter::abandon() {
  if (!file_) return;
  std::fclose(file_);
  file_ = nullptr;
  std::error_code ec;
  std::filesystem::remove(tmp_, ec);
}

Expected<AtomicFileWriter> AtomicFileWriter::create(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::exists(dir, ec)) return Status::ioError(path + ": folder " + dir.string() + " does not exist");
  std::random_device rd;
  AtomicFileWriter w;
  w.path_ = path;
  w.tmp_ = (dir / ("." + target.filename().string() + ".tmp" + std::to_string(getpid()) + "_" +
                   std::to_string(rd())))
               .string();
  const int fd = ::open(w.tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return Status::ioError(path + ": cannot create temporary file: " + std::strerror(errno));
  w.file_ = ::fdopen(fd, "wb");
  if (!w.file_) {
    ::close(fd);
    fs::remove(w.tmp_, ec);
    return Status::ioError(path + ": cannot open temporary file");
  }
  return w;
}

bool AtomicFileWriter::write(const void* data, size_t size) {
  return file_ && std::fwrite(data, 1, size, file_) == size;
}

Status AtomicFileWriter::commit() {
  if (!file_) return Status::ioError(path_ + ": not open for writing");
  // ferror: an earlier short write must not be renamed into place as a whole file.
  const bool ok = std::fflush(file_) == 0 && std::ferror(file_) == 0 && ::fsync(fileno(file_)) == 0;
  const int why = errno;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  std::error_code ec;
  if (!ok || !closed) {
    std::filesystem::remove(tmp_, ec);
    return Status::ioError(path_ + ": write failed: " + std::strerror(ok ? errno : why));
  }
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) {
    const std::string msg = ec.message();
    std::filesystem::remove(tmp_, ec);
    return Status::ioError(path_ + ": cannot rename into place: " + msg);
  }
  return Status::ok();
}

Status writeFileAtomic(const std::string& path, std::span<const uint8_t> bytes) {
  auto w = AtomicFileWriter::create(path);
  if (!w) return w.status();
  if (!w->write(bytes.data(), bytes.size())) {
    const Status failed = w->commit();  // reports the error and removes the temporary
    return failed ? Status::ioError(path + ": write failed") : failed;
  }
  return w->commit();
}

Status writeFileAtomic(const std::string& path, const std::string& text) {
  return writeFileAtomic(
      path, std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

Status syncPath(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Status::ioError(path + ": cannot open to sync: " + std::strerror(errno));
  const bool synced = ::fsync(fd) == 0;
  const int sync_errno = errno;
  ::close(fd);
  if (!synced) return Status::ioError(path + ": cannot sync: " + std::strerror(sync_errno));
  return Status::ok();
}

Expected<std::string> readFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Status::notFound(path + ": no such file");
  // A folder opens as a stream on Linux and reads as nothing: an error, not an empty file.
  if (std::filesystem::is_directory(path, ec)) return Status::ioError(path + ": is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::ioError(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace tread
