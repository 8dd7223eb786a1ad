#pragma once
/// @file BagFileReader.hpp
/// One storage file of a bag (a `.db3` or an `.mcap`), read in log-time order (private to the io module).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"
#include "tread/io/Bag.hpp"

namespace tread {

/// What the folder-level reader merges: the topics of one file with counts taken from its data, and its
/// messages in non-decreasing log time.
class BagFileReader {
 public:
  virtual ~BagFileReader() = default;
  /// Topics declared in the file, message_count counted from the file's messages.
  virtual const std::vector<BagTopic>& topics() const = 0;
  /// @return true with the next message, false at the end, BadInput on corrupt data.
  virtual Expected<bool> next(BagMessage& msg) = 0;
  virtual Status rewind() = 0;
  /// Messages among those read since the open or the last rewind that were zstd frames, decompressed as they
  /// were read (rosbag2's MESSAGE compression).
  virtual int64_t decompressedMessages() const { return 0; }
  /// True when the file was compressed whole (rosbag2's FILE compression) and is read from a decompressed
  /// copy.
  virtual bool compressedWhole() const { return false; }
  /// MCAP chunks by compression ("" for uncompressed, "lz4", "zstd"); empty for sqlite3.
  virtual std::map<std::string, int64_t> chunkCompressions() const { return {}; }
};

}  // namespace tread
