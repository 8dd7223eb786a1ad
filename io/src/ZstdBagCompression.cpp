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

/// Names the compressed file and the temporary. A full disk or a file-size limit is the user's to fix (exit 2
/// with the reason), as for every output.
Status temporaryWriteError(const std::string& path, const std::string& temp, int err) {
  const std::string m =
      path + ": cannot decompress into the temporary file " + temp + ": " + std::strerror(err);
  return err == ENOSPC || err == EFBIG || err == EDQUOT ? Status::badInput(m) : Status::ioError(m);
}

Status writeAll(int fd, const uint8_t* data, size_t n, const std::string& path, const std::string& temp) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return temporaryWriteError(path, temp, errno);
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

/// Streams the zstd data of `in` into `fd`, at most kMaxDecompressedBagFileBytes.
Status decompressStream(std::FILE* in, int fd, const std::string& path, const std::string& temp) {
  std::unique_ptr<ZSTD_DCtx, size_t (*)(ZSTD_DCtx*)> ctx(ZSTD_createDCtx(), ZSTD_freeDCtx);
  if (!ctx) return Status::internal("cannot create a zstd decompression context");
  std::vector<uint8_t> packed(ZSTD_DStreamInSize()), block(ZSTD_DStreamOutSize());
  uint64_t read_total = 0, written = 0;
  size_t left = 0;
  auto drain = [&](ZSTD_inBuffer& buffer) -> Status {
    do {
      ZSTD_outBuffer o{block.data(), block.size(), 0};
      left = ZSTD_decompressStream(ctx.get(), &o, &buffer);
      if (ZSTD_isError(left))
        return Status::badInput(path + ": not zstd data, or corrupt: " + ZSTD_getErrorName(left));
      written += o.pos;
      if (written > kMaxDecompressedBagFileBytes)
        return Status::badInput(path + ": decompresses to more than " +
                                std::to_string(kMaxDecompressedBagFileBytes) +
                                " bytes (the bound for one "
                                "storage file, doc/formats.md)");
      if (Status s = writeAll(fd, block.data(), o.pos, path, temp); !s) return s;
      // Done with this input once it is consumed and nothing waits in the context: the block was not filled,
      // or the frame ended with it. (Calling again with no input at a frame's end would start reading the
      // next frame's header, and its size hint would read as a frame cut short.)
      if (buffer.pos == buffer.size && (o.pos < o.size || left == 0)) break;
    } while (true);
    return Status::ok();
  };
  while (true) {
    const size_t n = std::fread(packed.data(), 1, packed.size(), in);
    if (n == 0) break;
    read_total += n;
    ZSTD_inBuffer buffer{packed.data(), n, 0};
    if (Status s = drain(buffer); !s) return s;
  }
  if (std::ferror(in)) return Status::ioError(path + ": read error: " + std::strerror(errno));
  if (read_total == 0) return Status::badInput(path + ": empty file, not zstd data");
  if (left != 0) return Status::badInput(path + ": zstd data ends inside a frame (truncated file)");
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
  return true;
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
  std::string temp = (dir / "tread-bag-XXXXXX").string();
  FileDescriptor fd(::mkstemp(temp.data()));
  if (fd.get() < 0) return temporaryWriteError(path, temp, errno);
  std::unique_ptr<DecompressedStorageFile> file;
  try {
    file.reset(new DecompressedStorageFile(temp));  // owns the temporary from here on: removed on failure
  } catch (...) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw;
  }
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> in(std::fopen(path.c_str(), "rb"), std::fclose);
  if (!in) return Status::badInput(path + ": cannot open: " + std::strerror(errno));
  Status s = decompressStream(in.get(), fd.get(), path, temp);
  if (const int err = fd.close(); err != 0 && s) s = temporaryWriteError(path, temp, err);
  if (!s) return s;
  return file;
}

DecompressedStorageFile::~DecompressedStorageFile() {
  std::error_code ec;
  fs::remove(temp_path_, ec);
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
