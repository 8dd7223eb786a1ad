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
/// appears at the path, and a previous file there is untouched.
class AtomicFileWriter {
 public:
  AtomicFileWriter() = default;
  ~AtomicFileWriter();
  AtomicFileWriter(AtomicFileWriter&& other) noexcept;
  AtomicFileWriter& operator=(AtomicFileWriter&& other) noexcept;
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  /// @return IoError naming the path when the folder does not exist or the temporary cannot be created.
  static Expected<AtomicFileWriter> create(const std::string& path);
  /// Appends bytes. @return false on a short write (commit() then fails as well).
  [[nodiscard]] bool write(const void* data, size_t size);
  /// Flushes, fsyncs and renames into place. @return IoError naming the path; the temporary is removed.
  [[nodiscard]] Status commit();
  bool isOpen() const { return file_ != nullptr; }
  const std::string& path() const { return path_; }

 private:
  void abandon();
  std::string path_, tmp_;
  std::FILE* file_ = nullptr;
};

/// Writes `bytes` to `path` atomically (a temporary in the same folder renamed over the target).
/// @return IoError naming the path on failure; the previous file, if any, is then untouched.
Status writeFileAtomic(const std::string& path, std::span<const uint8_t> bytes);
/// Same for text.
Status writeFileAtomic(const std::string& path, const std::string& text);
/// fsyncs a file or a folder (a folder after a rename in it, so the rename survives a power cut).
/// @return IoError naming the path.
Status syncPath(const std::string& path);
/// Reads a whole file. @return NotFound / IoError naming the path.
Expected<std::string> readFile(const std::string& path);

}  // namespace tread
