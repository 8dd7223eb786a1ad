#pragma once
/// @file AtomicFile.hpp
/// Whole-file writes that never leave a half-written file: write beside the target, fsync, rename.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <span>
#include <string>

#include "tread/core/Status.hpp"

namespace tread {

/// A file written in pieces that appears at its path only when commit() succeeds: the pieces go to a
/// temporary beside the target (same folder, so the rename is atomic), which commit() flushes, fsyncs and
/// renames into place. A writer destroyed or abandoned before commit() removes its temporary: nothing
/// appears at the path, and a previous file there is untouched. Where the kernel offers it the temporary is
/// an unnamed O_TMPFILE file, so even a process killed by a signal leaves nothing behind; named temporaries
/// of killed writers are removed by the next writer of the same path.
class AtomicFileWriter {
 public:
  AtomicFileWriter() = default;
  ~AtomicFileWriter();
  AtomicFileWriter(AtomicFileWriter&& other) noexcept;
  AtomicFileWriter& operator=(AtomicFileWriter&& other) noexcept;
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  /// @return BadInput naming the path when the folder does not exist or cannot be written, or the path exists
  ///   and is not a regular file; IoError when the temporary cannot be created for another reason.
  static Expected<AtomicFileWriter> create(const std::string& path);
  /// Appends bytes. @return false on a short write (commit() then fails as well).
  [[nodiscard]] bool write(const void* data, size_t size);
  /// Flushes, fsyncs and renames into place. @return BadInput naming the path for a full disk or a file-size
  ///   limit, IoError for another failure; the temporary is removed.
  [[nodiscard]] Status commit();
  bool isOpen() const { return file_ != nullptr; }
  const std::string& path() const { return path_; }

 private:
  void abandon();
  std::string path_, tmp_;
  std::FILE* file_ = nullptr;
  bool anonymous_ = false;  ///< an O_TMPFILE file, named tmp_ only in commit()
  int write_errno_ = 0;     ///< errno of the first failed write()
};

/// Writes `bytes` to `path` atomically (a temporary in the same folder renamed over the target).
/// @return IoError naming the path on failure; the previous file, if any, is then untouched.
Status writeFileAtomic(const std::string& path, std::span<const uint8_t> bytes);
/// Same for text.
Status writeFileAtomic(const std::string& path, const std::string& text);
/// fsyncs a file or a folder (a folder after a rename in it, so the rename survives a power cut).
/// @return IoError naming the path.
Status syncPath(const std::string& path);

/// A failed file-system call as a Status: "message: strerror(err)", BadInput when the user can fix it (a full
/// disk, a file-size limit, a read-only, missing or forbidden folder), IoError otherwise.
[[nodiscard]] Status fileSystemError(const std::string& message, int err);
/// Reads a whole regular file (core/InputFile.hpp). @param max_bytes the largest accepted size.
/// @return NotFound naming the path when absent; BadInput naming it for a folder, FIFO, device, link loop or
/// a
///   file above max_bytes; IoError on a read error.
Expected<std::string> readFile(const std::string& path, uint64_t max_bytes = UINT64_MAX);

}  // namespace tread
