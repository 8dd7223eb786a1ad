#pragma once
/// @file McapFileReader.hpp
/// Reader of one MCAP file, written from the MCAP specification (private to the io module).

#include <cstdint>
#include <fstream>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "BagFileReader.hpp"

namespace tread {

/// Opens an MCAP file by reading it linearly once, record by record and chunk by chunk, without
/// trusting the summary section: every record length is checked against the file, chunks are
/// decompressed (none, lz4, zstd) and their CRCs checked, the data-section and summary CRCs checked when
/// non-zero, and the Footer and trailing magic required. The pass builds an index of the messages, which
/// are then handed out in log-time order (stable, so equal times keep file order).
class McapFileReader : public BagFileReader {
 public:
  /// Whether open() checks the chunk, data-section and summary CRCs. Skip exists for the fuzz harness
  /// (fuzz/fuzz_mcap_nocrc.cpp), so that mutated bytes reach the record decoder instead of ending at a CRC
  /// mismatch; every bag reader uses Check.
  enum class Crc { Check, Skip };

  /// @return NotFound for a missing file, BadInput naming the file, offset and record for a
  ///   truncated or corrupt one, Unsupported for an unknown chunk compression.
  static Expected<std::unique_ptr<McapFileReader>> open(const std::string& path, Crc crc = Crc::Check);

  const std::vector<BagTopic>& topics() const override { return topics_; }
  Expected<bool> next(BagMessage& msg) override;
  Status rewind() override;
  std::map<std::string, int64_t> chunkCompressions() const override;
  /// Header profile ("ros2" for rosbag2 files).
  const std::string& profile() const { return profile_; }

 private:
  /// Where a chunk's compressed records lie in the file.
  struct ChunkLocation {
    uint64_t records_offset = 0;
    uint64_t compressed_size = 0;
    uint64_t uncompressed_size = 0;
    std::string compression;
  };
  /// One message: in chunk `chunk` at `offset` of its uncompressed records, or (chunk < 0) at file `offset`.
  struct Entry {
    int64_t log_time = 0;
    int32_t chunk = -1;
    uint64_t offset = 0;
    uint64_t size = 0;
    uint16_t channel = 0;
  };

  explicit McapFileReader(std::string path) : path_(std::move(path)) {}
  Status scan();
  /// Parses Schema / Channel / Message records of the data section or of one chunk's records.
  void parseRecords(std::span<const uint8_t> records, int32_t chunk, uint64_t base_offset);
  void parseRecord(uint8_t op, std::span<const uint8_t> content, int32_t chunk, uint64_t content_offset);
  Status readAt(uint64_t offset, uint64_t size, std::vector<uint8_t>& out);
  Status fail(uint64_t offset, const std::string& what) const;

  std::string path_;
  bool check_crc_ = true;
  std::ifstream in_;
  uint64_t file_size_ = 0;
  std::string profile_;
  std::map<uint16_t, std::pair<std::string, std::pair<std::string, std::string>>>
      schemas_;  // name, (enc, data)
  std::map<uint16_t, size_t> topic_of_channel_;
  std::vector<BagTopic> topics_;
  std::vector<ChunkLocation> chunks_;
  std::vector<Entry> entries_;
  size_t cursor_ = 0;
  int32_t cached_chunk_ = -1;
  std::vector<uint8_t> cache_;
};

}  // namespace tread
