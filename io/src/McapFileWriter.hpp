#pragma once
/// @file McapFileWriter.hpp
/// Writer of one MCAP file as rosbag2's mcap storage writes it (private to the io module).

#include <cstdint>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "BagFileWriter.hpp"

namespace tread {

/// Writes magic, Header (profile "ros2"), Schema (encoding "ros2msg") and Channel records (message encoding
/// from the topic, metadata `offered_qos_profiles` and `topic_type_hash`) and Messages inside Chunks
/// (compression "", "lz4" or "zstd", uncompressed CRC), a Message Index per channel after each chunk,
/// DataEnd with the data-section CRC, a summary (Schemas, Channels, Statistics, Chunk Indexes), Summary
/// Offsets, and the Footer with the summary CRC.
class McapFileWriter : public BagFileWriter {
 public:
  /// @param compression "none" or "" (uncompressed), "lz4" or "zstd".
  /// @return Unsupported for another compression, IoError if the file cannot be created.
  static Expected<std::unique_ptr<McapFileWriter>> create(const std::string& path,
                                                          const std::string& compression);

  Status addTopic(const BagTopic& topic, uint16_t id) override;
  Status write(const BagMessage& msg, uint16_t topic_id) override;
  Status finish(const std::string& metadata_yaml) override;

 private:
  struct ChunkIndexEntry {
    uint64_t start = 0, end = 0, offset = 0, length = 0, index_length = 0, compressed = 0, uncompressed = 0;
    std::map<uint16_t, uint64_t> index_offsets;
  };
  McapFileWriter(std::string path, std::string compression)
      : path_(std::move(path)), compression_(std::move(compression)) {}
  Status emit(const std::vector<uint8_t>& bytes);
  Status flushChunk();

  std::string path_;
  std::string compression_;
  std::ofstream out_;
  uint64_t pos_ = 0;
  uint32_t crc_ = 0;  ///< of the data section, then restarted for the summary
  std::vector<uint8_t> chunk_;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>>
      chunk_messages_;  // channel -> (time, offset)
  uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  std::vector<std::vector<uint8_t>> schema_records_, channel_records_;  // contents, repeated in the summary
  std::map<std::string, uint16_t> schema_of_type_;
  std::map<uint16_t, uint32_t> sequence_;
  std::map<uint16_t, uint64_t> channel_counts_;
  std::vector<ChunkIndexEntry> chunk_index_;
  uint64_t message_count_ = 0, start_ = 0, end_ = 0;
};

}  // namespace tread
