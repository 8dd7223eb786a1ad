#include "ZstdBagCompression.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zstd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "ChunkCodec.hpp"
#include "tread/core/Limits.hpp"

namespace tread {

namespace {

namespace fs = std::filesystem;

/// Names the temporary (the caller adds the compressed file). A full disk or a file-size limit is the user's
/// to fix (exit 2 with the reason), as for every output.
Status temporaryWriteError(const std::string& temp, int err) {
  const std::string m = "cannot decompress into the temporary file " + temp + ": " + std::strerror(err);
  return err == ENOSPC || err == EFBIG || err == EDQUOT ? Status::badInput(m) : Status::ioError(m);
}

Status writeAll(int fd, const uint8_t* data, size_t n, const std::string& temp) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return temporaryWriteError(temp, errno);
    }
    data += w;
    n -= static_cast<size_t>(w);
  }
  return Status::ok();
}

/// Closes a file descriptor on every path out, exceptions included.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  int get() const { return fd_; }
  /// Closes now. @return 0, or the errno of a failed close.
  int close() {
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc == 0 ? 0 : errno;
  }

 private:
  int fd_;
};

/// Streams the zstd data of `in` into `fd`, at most kMaxDecompressedBagFileBytes. Errors do not name the
/// compressed file: the caller does.
Status decompressStream(std::FILE* in, int fd, const std::string& temp) {
  ZstdStreamDecoder decoder;
  std::vector<uint8_t> packed(ZSTD_DStreamInSize());
  uint64_t read_total = 0, written = 0;
  const auto write = [&](std::span<const uint8_t> block) {
    written += block.size();
    if (written > kMaxDecompressedBagFileBytes)
      return Status::badInput("decompresses to more than " + std::to_string(kMaxDecompressedBagFileBytes) +
                              " bytes (the bound for one storage file, doc/formats.md)");
    return writeAll(fd, block.data(), block.size(), temp);
  };
  while (const size_t n = std::fread(packed.data(), 1, packed.size(), in)) {
    read_total += n;
    if (Status s = decoder.feed({packed.data(), n}, write); !s) return s;
  }
  if (std::ferror(in)) return Status::ioError(std::string("read error: ") + std::strerror(errno));
  if (read_total == 0) return Status::badInput("empty file, not zstd data");
  if (!decoder.atFrameEnd()) return Status::badInput("zstd data ends inside a frame (truncated file)");
  return Status::ok();
}

void replaceAll(std::string& s, const std::string& from, const std::string& to) {
  if (from.empty()) return;
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
}

}  // namespace

ZstdMessageReader::ZstdMessageReader(std::unique_ptr<BagFileReader> inner, std::string path,
                                     CompressedMessages which)
    : inner_(std::move(inner)), path_(std::move(path)), which_(which) {}

Expected<bool> ZstdMessageReader::next(BagMessage& msg) {
  auto got = inner_->next(msg);
  if (!got || !*got) return got;
  if (!startsWithZstdFrame(msg.data)) {
    if (which_ == CompressedMessages::WhenFramed) return true;
    return Status::badInput(path_ + ": a message on " + msg.topic +
                            " is not a zstd frame, but metadata.yaml says compression_mode MESSAGE");
  }
  auto raw = decompressZstdFrames(msg.data, kMaxMessageBytes);
  if (!raw) return raw.status().withContext(path_ + ": a compressed message on " + msg.topic);
  msg.data = std::move(*raw);
  ++decompressed_;
  return true;
}

Status ZstdMessageReader::rewind() {
  decompressed_ = 0;
  return inner_->rewind();
}

Expected<std::unique_ptr<DecompressedStorageFile>> DecompressedStorageFile::decompress(
    const std::string& path) {
  // TMPDIR (or /tmp when it is unset); a TMPDIR that is no folder is refused, not replaced by /tmp, since the
  // user may have set it to keep a large file off /tmp.
  std::error_code ec;
  const fs::path dir = fs::temp_directory_path(ec);
  if (ec)
    return Status::ioError(
        path + ": the temporary folder to decompress into (TMPDIR) is not a folder: " + ec.message());
  // The owner first, so that the temporary is removed on every way out from the moment it exists.
  std::unique_ptr<DecompressedStorageFile> file(new DecompressedStorageFile());
  std::string temp = (dir / "tread-bag-XXXXXX").string();
  FileDescriptor fd(::mkstemp(temp.data()));
  if (fd.get() < 0) return temporaryWriteError(temp, errno).withContext(path);
  file->temp_path_ = temp;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> in(std::fopen(path.c_str(), "rb"), std::fclose);
  if (!in) return Status::badInput(path + ": cannot open: " + std::strerror(errno));
  Status s = decompressStream(in.get(), fd.get(), temp);
  if (const int err = fd.close(); err != 0 && s) s = temporaryWriteError(temp, err);
  if (!s) return s.withContext(path);
  return file;
}

DecompressedStorageFile::~DecompressedStorageFile() {
  std::error_code ec;
  if (!temp_path_.empty()) fs::remove(temp_path_, ec);
}

DecompressedFileReader::DecompressedFileReader(std::unique_ptr<BagFileReader> inner,
                                               std::unique_ptr<DecompressedStorageFile> file,
                                               std::string original_path)
    : inner_(std::move(inner)), file_(std::move(file)), original_path_(std::move(original_path)) {}

// The storage reader holds the temporary open: it goes first, then the file.
DecompressedFileReader::~DecompressedFileReader() {
  inner_.reset();
}

Status nameOriginalFile(const Status& s, const std::string& temp, const std::string& original) {
  if (s.isOk()) return s;
  std::string m = s.message();
  replaceAll(m, temp, original + " (decompressed)");
  return {s.code(), m};
}

Expected<bool> DecompressedFileReader::next(BagMessage& msg) {
  auto got = inner_->next(msg);
  if (!got) return nameOriginalFile(got.status(), file_->path(), original_path_);
  return got;
}

Status DecompressedFileReader::rewind() {
  return nameOriginalFile(inner_->rewind(), file_->path(), original_path_);
}

}  // namespace tread
