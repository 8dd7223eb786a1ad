#pragma once
/// @file ZstdBagCompression.hpp
/// Reading bags recorded with rosbag2's zstd compression (rosbag2_compression_zstd; private to the io
/// module): MESSAGE mode compresses each message's serialized bytes as a zstd frame inside an ordinary
/// storage file; FILE mode compresses each storage file whole (`bag_0.db3` -> `bag_0.db3.zstd`) when it is
/// closed.

#include <memory>
#include <string>

#include "BagFileReader.hpp"

namespace tread {

/// Which messages of a storage file are zstd frames.
enum class CompressedMessages {
  All,         ///< metadata.yaml says MESSAGE: a payload that is not a zstd frame is corrupt
  WhenFramed,  ///< a folder rebuilt without metadata.yaml: payloads that start with the zstd magic
};

/// A storage file's reader whose messages are decompressed as they are read.
class ZstdMessageReader : public BagFileReader {
 public:
  /// @param path the storage file, named in errors.
  ZstdMessageReader(std::unique_ptr<BagFileReader> inner, std::string path, CompressedMessages which);
  const std::vector<BagTopic>& topics() const override { return inner_->topics(); }
  /// @return BadInput naming the file and topic for a payload that is corrupt, larger than kMaxMessageBytes
  ///   once decompressed, or (CompressedMessages::All) not a zstd frame.
  Expected<bool> next(BagMessage& msg) override;
  Status rewind() override;
  int64_t decompressedMessages() const override { return decompressed_; }
  std::map<std::string, int64_t> chunkCompressions() const override { return inner_->chunkCompressions(); }

 private:
  std::unique_ptr<BagFileReader> inner_;
  std::string path_;
  CompressedMessages which_;
  int64_t decompressed_ = 0;
};

/// A storage file decompressed into a temporary file of its own, removed when this object is destroyed.
class DecompressedStorageFile {
 public:
  /// Decompresses `path` (zstd frames, at most kMaxDecompressedBagFileBytes) into a new file in the system's
  /// temporary folder (TMPDIR, else /tmp). @return BadInput naming `path` for data that is not zstd, corrupt,
  ///   truncated or too large, and for a full disk or a file-size limit while writing the temporary (with
  ///   the reason); IoError naming `path` and the folder for another write failure or a TMPDIR that is no
  ///   folder. Nothing is left behind on failure.
  static Expected<std::unique_ptr<DecompressedStorageFile>> decompress(const std::string& path);
  ~DecompressedStorageFile();
  DecompressedStorageFile(const DecompressedStorageFile&) = delete;
  DecompressedStorageFile& operator=(const DecompressedStorageFile&) = delete;

  /// The temporary file's path.
  const std::string& path() const { return temp_path_; }

 private:
  DecompressedStorageFile() = default;
  std::string temp_path_;  ///< empty until mkstemp made the file
};

/// `s` with the path `temp` replaced by "<original> (decompressed)": errors name the file the user gave.
Status nameOriginalFile(const Status& s, const std::string& temp, const std::string& original);

/// The reader of a decompressed temporary: keeps the temporary for as long as it reads, and names the
/// compressed file, not the temporary, in its errors.
class DecompressedFileReader : public BagFileReader {
 public:
  DecompressedFileReader(std::unique_ptr<BagFileReader> inner, std::unique_ptr<DecompressedStorageFile> file,
                         std::string original_path);
  ~DecompressedFileReader() override;
  const std::vector<BagTopic>& topics() const override { return inner_->topics(); }
  Expected<bool> next(BagMessage& msg) override;
  Status rewind() override;
  bool compressedWhole() const override { return true; }
  std::map<std::string, int64_t> chunkCompressions() const override { return inner_->chunkCompressions(); }

 private:
  std::unique_ptr<BagFileReader> inner_;
  std::unique_ptr<DecompressedStorageFile> file_;
  std::string original_path_;
};

}  // namespace tread
